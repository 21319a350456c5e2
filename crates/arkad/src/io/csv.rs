//! A numeric CSV table with a header, read by the `csv` crate.
//!
//! The syntax every arkad table accepts: comma-separated, the first non-blank line is the
//! header, RFC 4180 quoting, cells trimmed of surrounding spaces, a UTF-8 byte-order mark
//! ignored, blank lines and lines starting with `#` skipped, every row as wide as the header.
//! Cells are parsed as numbers only when a reader asks for them ([`Table::value`]), so columns
//! a reader does not use may hold anything.
//!
//! Every fault is an [`Error::Csv`], shown `file:line:column: message` with the 1-based line
//! of the file (comments and blank lines counted) and the 1-based field number.
//!
//! Joint columns are headed by number (`q1…qn`, `qd1…`, one per configuration joint in
//! configuration order) or by joint name (`q:panda_joint1`, …; issue 17). [`JointHeadings`]
//! writes either form; [`Table::with_joint_names`] reads the named form as the numbered one,
//! so every reader that looks its columns up by number accepts both, named columns in any
//! order.

use std::io::Read;
use std::path::Path;

use ::csv::{ReaderBuilder, StringRecord, Trim};

use crate::error::{Error, Result};

/// The prefixes of joint columns: positions, velocities, accelerations, jerks, efforts.
pub const JOINT_PREFIXES: [&str; 5] = ["q", "qd", "qdd", "qddd", "tau"];

/// How a CSV writer heads its joint columns: `q1…qn`, or `q:NAME` by joint name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointHeadings<'a> {
    /// `PREFIX1…PREFIXn` for `n` joints.
    Numbered(usize),
    /// `PREFIX:NAME`, one per joint name, in configuration order.
    Named(&'a [&'a str]),
}

impl JointHeadings<'_> {
    /// Number of joints.
    pub fn count(&self) -> usize {
        match self {
            Self::Numbered(n) => *n,
            Self::Named(names) => names.len(),
        }
    }

    /// The heading of joint `k` (0-based) for `prefix` (one of [`JOINT_PREFIXES`]).
    pub fn heading(&self, prefix: &str, k: usize) -> String {
        match self {
            Self::Numbered(_) => format!("{prefix}{}", k + 1),
            Self::Named(names) => format!("{prefix}:{}", names[k]),
        }
    }

    /// The headings of every joint for `prefix`, in configuration order.
    pub fn headings(&self, prefix: &str) -> Vec<String> {
        (0..self.count()).map(|k| self.heading(prefix, k)).collect()
    }
}

/// One data row and the file line it starts on.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    line: usize,
    record: StringRecord,
}

/// A CSV table: the header's column names and the rows, cells kept as text until read.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    source_name: String,
    header: Vec<String>,
    /// The headings as written, for messages (they differ from `header` where
    /// [`Table::with_joint_names`] renamed `q:NAME` to `qK`).
    written: Vec<String>,
    header_line: usize,
    rows: Vec<Row>,
}

impl Table {
    /// Reads a table file; the path names it in errors.
    pub fn read_file(path: &Path) -> Result<Self> {
        let file = std::fs::File::open(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::read(file, &path.display().to_string())
    }

    /// Reads a table from text; `source_name` names it in errors.
    pub fn from_text(text: &str, source_name: &str) -> Result<Self> {
        Self::read(text.as_bytes(), source_name)
    }

    /// Reads a table from `reader`; `source_name` names it in errors.
    ///
    /// Errors: no header (an empty file), a row with another number of cells than the
    /// header, text that is not UTF-8. A leading UTF-8 byte-order mark is skipped.
    pub fn read<R: Read>(mut reader: R, source_name: &str) -> Result<Self> {
        let mut table = Table {
            source_name: source_name.to_string(),
            header: Vec::new(),
            written: Vec::new(),
            header_line: 0,
            rows: Vec::new(),
        };
        // The whole text first: the csv crate's line count skips blank lines, so lines are
        // counted here from each record's byte offset instead (and comments are skipped here
        // rather than by the crate, whose offsets would then point before them).
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .map_err(|e| table.error(1, None, format!("cannot read: {e}")))?;
        // A UTF-8 byte-order mark, as spreadsheet programs write it, is not part of the header.
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
        let mut lines = LineCounter::default();
        let mut csv = ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(Trim::All)
            .from_reader(bytes);
        for record in csv.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(1, |p| lines.line_at(bytes, p.byte()));
                table.csv_fault(&e, line)
            })?;
            let line = record
                .position()
                .map_or(1, |p| lines.line_at(bytes, p.byte()));
            if is_blank_or_comment(&record) {
                continue;
            }
            if table.header_line == 0 {
                table.header = record.iter().map(str::to_string).collect();
                table.written.clone_from(&table.header);
                table.header_line = line;
            } else if record.len() != table.header.len() {
                return Err(table.error(
                    line,
                    None,
                    format!("{} values for {} columns", record.len(), table.header.len()),
                ));
            } else {
                table.rows.push(Row { line, record });
            }
        }
        if table.header_line == 0 {
            return Err(table.error(1, None, "empty file: no header"));
        }
        Ok(table)
    }

    /// The name errors give the table (a path, or a description).
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// The column names, in file order.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The 1-based file line of the header.
    pub fn header_line(&self) -> usize {
        self.header_line
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no data rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The index of the column named `name`, if any (the first of that name).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|n| n == name)
    }

    /// The index of the column named `name`; an error on the header line naming the columns
    /// there are when it is missing.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.find(name).ok_or_else(|| {
            self.header_error(format!(
                "no column '{name}' in the header ({})",
                self.header.join(",")
            ))
        })
    }

    /// The table with its joint columns headed by name (`PREFIX:NAME`, a prefix of
    /// [`JOINT_PREFIXES`], `names` the joints in configuration order) renamed to their
    /// numbered heading (`PREFIXk`, `k` the 1-based place of NAME in `names`), so that a
    /// reader looking up `q1…qn` reads both forms, named columns in any order. Messages about
    /// a cell keep the heading as written.
    ///
    /// Errors, on the header line naming the heading: a name that is not one of `names`, a
    /// joint headed twice for one prefix (`q:a` beside `q:a` or beside its `qK`), and a prefix
    /// that names some joints but not all (naming the missing ones).
    pub fn with_joint_names(mut self, names: &[&str]) -> Result<Self> {
        let mut renamed = self.header.clone();
        for (c, heading) in self.header.iter().enumerate() {
            let Some((prefix, name)) = heading.split_once(':') else {
                continue;
            };
            if !JOINT_PREFIXES.contains(&prefix) {
                continue;
            }
            let k = names.iter().position(|n| *n == name).ok_or_else(|| {
                self.error(
                    self.header_line,
                    Some(c),
                    format!(
                        "column '{heading}': unknown joint '{name}' (the joints are {})",
                        names.join(", ")
                    ),
                )
            })?;
            renamed[c] = format!("{prefix}{}", k + 1);
        }
        for (c, heading) in renamed.iter().enumerate() {
            if let Some(first) = renamed[..c].iter().position(|h| h == heading) {
                if renamed[first] != self.header[first] || self.header[c] != *heading {
                    return Err(self.error(
                        self.header_line,
                        Some(c),
                        format!(
                            "column '{}' heads the same joint as column '{}'",
                            self.written[c], self.written[first]
                        ),
                    ));
                }
            }
        }
        for prefix in JOINT_PREFIXES {
            let named = |h: &String| h.split_once(':').is_some_and(|(p, _)| p == prefix);
            if !self.header.iter().any(named) {
                continue;
            }
            let missing: Vec<&str> = (1..=names.len())
                .filter(|k| !renamed.contains(&format!("{prefix}{k}")))
                .map(|k| names[k - 1])
                .collect();
            if !missing.is_empty() {
                return Err(self.header_error(format!(
                    "the '{prefix}:' columns miss joint{} {} (the header must name every joint)",
                    if missing.len() == 1 { "" } else { "s" },
                    missing.join(", ")
                )));
            }
        }
        self.header = renamed;
        Ok(self)
    }

    /// The 1-based file line of data row `row`.
    ///
    /// # Panics
    /// If `row >= len()`.
    pub fn line(&self, row: usize) -> usize {
        self.rows[row].line
    }

    /// The cell of data row `row` in `column` as a finite number; an error at that cell
    /// otherwise (NaN, inf, text).
    ///
    /// # Panics
    /// If `row >= len()` or `column` is not a header index.
    pub fn value(&self, row: usize, column: usize) -> Result<f64> {
        let r = &self.rows[row];
        let cell = &r.record[column];
        cell.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                self.error(
                    r.line,
                    Some(column),
                    format!(
                        "column '{}': '{cell}' is not a finite number",
                        self.written[column]
                    ),
                )
            })
    }

    /// The cells of data row `row` in `columns`, in that order, as finite numbers.
    pub fn values(&self, row: usize, columns: &[usize]) -> Result<Vec<f64>> {
        columns.iter().map(|&c| self.value(row, c)).collect()
    }

    /// An error at `line` (1-based) and, when given, at the 0-based column index `column`.
    pub fn error(&self, line: usize, column: Option<usize>, message: impl Into<String>) -> Error {
        Error::Csv {
            source_name: self.source_name.clone(),
            line,
            column: column.map(|c| c + 1),
            message: message.into(),
        }
    }

    /// An error on the header line.
    pub fn header_error(&self, message: impl Into<String>) -> Error {
        self.error(self.header_line, None, message)
    }

    /// An error at data row `row` and, when given, at the 0-based column index `column`.
    ///
    /// # Panics
    /// If `row >= len()`.
    pub fn row_error(
        &self,
        row: usize,
        column: Option<usize>,
        message: impl Into<String>,
    ) -> Error {
        self.error(self.line(row), column, message)
    }

    /// The reader's own fault (bad UTF-8) as an error at its position.
    fn csv_fault(&self, e: &::csv::Error, line: usize) -> Error {
        match e.kind() {
            ::csv::ErrorKind::Utf8 { err, .. } => {
                self.error(line, Some(err.field()), "the text is not valid UTF-8")
            }
            _ => self.error(line, None, e.to_string()),
        }
    }
}

/// The 1-based line of byte offsets met in increasing order, counting newlines once.
#[derive(Debug, Default)]
struct LineCounter {
    byte: usize,
    newlines: usize,
}

impl LineCounter {
    fn line_at(&mut self, text: &[u8], byte: u64) -> usize {
        let mut end = usize::try_from(byte).map_or(text.len(), |b| b.min(text.len()));
        // A record's offset is where the reader began, before the empty lines it skipped.
        while end < text.len() && matches!(text[end], b'\n' | b'\r') {
            end += 1;
        }
        if end > self.byte {
            self.newlines += text[self.byte..end].iter().filter(|&&b| b == b'\n').count();
            self.byte = end;
        }
        1 + self.newlines
    }
}

/// A whitespace-only line (one empty cell after trimming) or a comment: a line whose first
/// cell starts with `#` after trimming.
fn is_blank_or_comment(record: &StringRecord) -> bool {
    (record.len() == 1 && record[0].is_empty()) || record.get(0).is_some_and(|c| c.starts_with('#'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_rows_and_positions() {
        let text = "\u{feff}# made by hand\n\n t , q1 ,energy\n0, 1.5,x\n   \n1,2,y\n";
        let t = Table::from_text(text, "a.csv").unwrap();
        assert_eq!(t.header(), ["t", "q1", "energy"]);
        assert_eq!((t.header_line(), t.len()), (3, 2));
        assert_eq!((t.line(0), t.line(1)), (4, 6));
        let q1 = t.column("q1").unwrap();
        assert_eq!(t.values(1, &[0, q1]).unwrap(), [1.0, 2.0]);
        assert_eq!(
            t.value(0, 2).unwrap_err().to_string(),
            "a.csv:4:3: column 'energy': 'x' is not a finite number"
        );
        assert_eq!(
            t.column("tau1").unwrap_err().to_string(),
            "a.csv:3: no column 'tau1' in the header (t,q1,energy)"
        );
    }

    #[test]
    fn joint_headings_by_name_read_as_numbered() {
        let names = ["shoulder", "elbow"];
        let h = JointHeadings::Named(&names);
        assert_eq!(h.headings("qd"), ["qd:shoulder", "qd:elbow"]);
        assert_eq!(JointHeadings::Numbered(2).headings("tau"), ["tau1", "tau2"]);
        let text = "t,q:elbow,q:shoulder,energy,x:y\n0,2,1,x,z\n";
        let t = Table::from_text(text, "n.csv").unwrap();
        let t = t.with_joint_names(&names).unwrap();
        assert_eq!(t.header(), ["t", "q2", "q1", "energy", "x:y"]);
        assert_eq!(t.value(0, t.column("q1").unwrap()).unwrap(), 1.0);
        let t = Table::from_text("q:elbow,q:shoulder\n0,z\n", "m.csv").unwrap();
        let e = t.with_joint_names(&names).unwrap().value(0, 1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.csv:2:2: column 'q:shoulder': 'z' is not a finite number"
        );
        let numbered = Table::from_text("t,q1,q2\n0,1,2\n", "a.csv").unwrap();
        assert_eq!(numbered.clone().with_joint_names(&names).unwrap(), numbered);
    }

    #[test]
    fn bad_joint_headings_name_the_column() {
        let names = ["shoulder", "elbow"];
        let fault = |text: &str| {
            let t = Table::from_text(text, "b.csv").unwrap();
            t.with_joint_names(&names).unwrap_err().to_string()
        };
        assert_eq!(
            fault("# joints\nt,q:shoulder,q:wrist\n"),
            "b.csv:2:3: column 'q:wrist': unknown joint 'wrist' (the joints are shoulder, elbow)"
        );
        assert_eq!(
            fault("q:elbow,q2\n"),
            "b.csv:1:2: column 'q2' heads the same joint as column 'q:elbow'"
        );
        assert_eq!(
            fault("q:elbow,q:shoulder,qd:elbow\n"),
            "b.csv:1: the 'qd:' columns miss joint shoulder (the header must name every joint)"
        );
    }

    #[test]
    fn quoted_cells_and_bad_tables() {
        let t = Table::from_text("\"t\",\"q1\"\n\"0\",\"1e-3\"\n", "q.csv").unwrap();
        assert_eq!(t.value(0, 1).unwrap(), 1e-3);
        let e = Table::from_text("t,q1\n0\n", "s.csv").unwrap_err();
        assert_eq!(e.to_string(), "s.csv:2: 1 values for 2 columns");
        let e = Table::from_text("\n# only a comment\n", "e.csv").unwrap_err();
        assert_eq!(e.to_string(), "e.csv:1: empty file: no header");
        let e = Table::from_text("t,q1\n0,NaN\n", "n.csv").unwrap();
        assert!(e.value(0, 1).is_err());
        let bytes: &[u8] = b"t,q1\n0,\xff\n";
        let e = Table::read(bytes, "u.csv").unwrap_err();
        assert!(e.to_string().starts_with("u.csv:2:2: "), "{e}");
    }
}
