//! Where results came from: the git commit and dirty flag recorded at build
//! time, and the hash of the running executable.

use std::sync::OnceLock;

/// The commit the binary was built from, when it was built in a git checkout.
pub fn git_commit() -> Option<String> {
    option_env!("SUSPENSION_LAB_GIT_COMMIT").map(str::to_owned)
}

/// Whether the checkout had uncommitted changes when the binary was built.
pub fn git_dirty() -> Option<bool> {
    option_env!("SUSPENSION_LAB_GIT_DIRTY").map(|s| s == "true")
}

/// SHA-256 of the running executable: two results folders with the same hash
/// were written by exactly the same code.
pub fn binary_sha256() -> String {
    static HASH: OnceLock<String> = OnceLock::new();
    HASH.get_or_init(|| {
        use sha2::{Digest, Sha256};
        let bytes = std::env::current_exe()
            .and_then(std::fs::read)
            .unwrap_or_default();
        format!("{:x}", Sha256::digest(&bytes))
    })
    .clone()
}
