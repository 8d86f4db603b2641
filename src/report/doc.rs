//! The report as a small document tree: headings, paragraphs, lists, tables
//! and figures, in order. The renderers build it from the study alone; a
//! printer writes it ([`crate::report::markdown::print`] for Markdown), so
//! another format is one more printer, not another copy of the report.
//!
//! Text is inline Markdown (`**bold**`, `` `code` ``), which a printer for
//! another format translates.

/// How a table column's cells are aligned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text: left.
    Left,
    /// Numbers: right.
    Right,
    /// Marks: centred.
    Center,
}

/// A table: its header cells with their alignment, then its rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// The header's cells.
    pub head: Vec<String>,
    /// Each column's alignment (as many as the header's cells).
    pub align: Vec<Align>,
    /// The body's rows, each as many cells as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table.
    pub fn new() -> Table {
        Table::default()
    }

    /// Adds a left-aligned (text) column.
    pub fn text(mut self, head: impl Into<String>) -> Table {
        self.head.push(head.into());
        self.align.push(Align::Left);
        self
    }

    /// Adds a right-aligned (number) column.
    pub fn number(mut self, head: impl Into<String>) -> Table {
        self.head.push(head.into());
        self.align.push(Align::Right);
        self
    }

    /// Adds a centred (mark) column.
    pub fn mark(mut self, head: impl Into<String>) -> Table {
        self.head.push(head.into());
        self.align.push(Align::Center);
        self
    }

    /// Appends one row of cells.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }
}

/// One block of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading of level 1 (the title) to 3.
    Heading(u8, String),
    /// A paragraph of one line of inline text.
    Paragraph(String),
    /// A bulleted list, one inline text per item.
    List(Vec<String>),
    /// A table.
    Table(Table),
    /// An embedded figure: its caption and its file, relative to the report.
    Figure {
        /// What it shows.
        caption: String,
        /// Its PNG file's name.
        file: String,
    },
}

/// The report's document: its blocks in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Doc {
    /// The blocks, in reading order.
    pub blocks: Vec<Block>,
}

impl Doc {
    /// An empty document.
    pub fn new() -> Doc {
        Doc::default()
    }

    /// Appends a heading of `level` (1 to 3).
    pub fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.blocks.push(Block::Heading(level, text.into()));
    }

    /// Appends a paragraph.
    pub fn paragraph(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }

    /// Appends a list; an empty one is left out.
    pub fn list(&mut self, items: Vec<String>) {
        if !items.is_empty() {
            self.blocks.push(Block::List(items));
        }
    }

    /// Appends a table.
    pub fn table(&mut self, table: Table) {
        self.blocks.push(Block::Table(table));
    }

    /// Appends a figure.
    pub fn figure(&mut self, caption: impl Into<String>, file: impl Into<String>) {
        self.blocks.push(Block::Figure {
            caption: caption.into(),
            file: file.into(),
        });
    }

    /// The headings' texts at `level`, in order (what a table of contents or
    /// a test reads).
    pub fn headings(&self, level: u8) -> Vec<&str> {
        self.blocks
            .iter()
            .filter_map(|b| match b {
                Block::Heading(l, t) if *l == level => Some(t.as_str()),
                _ => None,
            })
            .collect()
    }
}
