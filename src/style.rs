//! How series look in every figure, without any drawing library: colours and
//! marker shapes that the algorithm identities and the report's figures share.

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour mixed halfway with white: the same series in a second role
    /// (designs tuned to a stationary road beside those tuned to the sample).
    pub fn lighter(self) -> Rgb {
        let mix = |c: u8| ((c as u16 + 255) / 2) as u8;
        Rgb(mix(self.0), mix(self.1), mix(self.2))
    }
}

/// A marker shape for scatter plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Small filled circle.
    Dot,
    /// Triangle.
    Triangle,
    /// Diamond.
    Diamond,
    /// Large cross.
    Cross,
    /// Small thin cross (the random-search control's many points).
    SmallCross,
    /// Large filled square with an outline.
    Square,
    /// Large filled circle with an outline.
    Ring,
    /// A wide open circle drawn around another marker (the design built).
    Halo,
}

/// The report's palette (Okabe–Ito, readable by colour-blind readers).
pub mod palette {
    use super::Rgb;
    /// The baseline design.
    pub const BASELINE: Rgb = Rgb(90, 90, 90);
    /// The paper's published design.
    pub const PUBLISHED: Rgb = Rgb(230, 159, 0);
    /// Blue (NSGA-II).
    pub const BLUE: Rgb = Rgb(0, 114, 178);
    /// Reddish purple (NSGA-III).
    pub const PURPLE: Rgb = Rgb(204, 121, 167);
    /// Bluish green (the weighted-sum GA: far from the published design's orange).
    pub const GREEN: Rgb = Rgb(0, 158, 115);
    /// Dark yellow (the random-search control), Okabe–Ito's yellow darkened
    /// to read on white.
    pub const OLIVE: Rgb = Rgb(160, 140, 0);
    /// A reference front, drawn under everything else.
    pub const REFERENCE: Rgb = Rgb(200, 200, 200);
    /// The ring around the design the verdict builds.
    pub const BUILT: Rgb = Rgb(0, 0, 0);
    /// Road profiles.
    pub const ROAD: Rgb = Rgb(120, 85, 60);
    /// Target lines in grey, lighter to darker as the target tightens (the
    /// 99 % and 99.9 % of the reference front's hypervolume).
    pub const TARGETS: [Rgb; 2] = [Rgb(165, 165, 165), Rgb(60, 60, 60)];
    /// Further series, in order: black (other named designs, far from
    /// NSGA-II's blue), sky blue, vermillion.
    pub const OTHERS: [Rgb; 3] = [Rgb(0, 0, 0), Rgb(86, 180, 233), Rgb(213, 94, 0)];
}
