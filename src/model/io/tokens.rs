//! The line tokenizer of the fixed-format files BModes and OpenFAST write
//! (BModes `.bmi` and section-property files, ElastoDyn main and blade
//! files): a line is whitespace-separated tokens, a value's label is the
//! token after it, `!` starts a comment outside quotes, a quoted token may
//! hold spaces (file names), and Fortran's `d` exponent (`1.5d3`) is a
//! number. Every token keeps its line, column and byte range, so that an
//! error points at it.

use super::geometry::{self, Fault, Value};
use crate::model::blade::{BladeError, BladeErrorKind};
use std::ops::Range;
use std::path::PathBuf;

/// One whitespace-separated token with its location.
#[derive(Debug, Clone)]
pub(super) struct Token<'a> {
    pub(super) text: &'a str,
    /// 1-based line.
    pub(super) line: usize,
    /// 1-based column (characters).
    pub(super) col: usize,
    pub(super) span: Range<usize>,
}

/// The lines of a fixed-format file, with `!` comments stripped (as BModes
/// and OpenFAST do), and the file name errors should carry.
pub(super) struct Lines<'a> {
    src: &'a str,
    /// (byte offset of the line start, the line without its comment).
    lines: Vec<(usize, &'a str)>,
    /// The file the locations refer to, when it is not the file that was
    /// given (a section-property or blade file).
    pub(super) file: Option<PathBuf>,
}

impl<'a> Lines<'a> {
    pub(super) fn new(src: &'a str, file: Option<PathBuf>) -> Lines<'a> {
        let mut lines = Vec::new();
        let mut start = 0;
        for raw in src.split_inclusive('\n') {
            let l = raw.trim_end_matches(['\n', '\r']);
            let l = match l.find('!') {
                Some(i) if !l[..i].contains(['\'', '"']) || l[..i].matches(['\'', '"']).count() % 2 == 0 => &l[..i],
                _ => l,
            };
            lines.push((start, l));
            start += raw.len();
        }
        Lines { src, lines, file }
    }

    /// The number of lines.
    pub(super) fn len(&self) -> usize {
        self.lines.len()
    }

    /// Line `i` (0-based) holds only whitespace or a comment.
    pub(super) fn is_blank(&self, i: usize) -> bool {
        self.lines[i].1.trim().is_empty()
    }

    /// The whitespace-separated tokens of line `i`; a token that starts
    /// with a quote runs to the matching quote (file names with spaces).
    pub(super) fn tokens(&self, i: usize) -> Vec<Token<'a>> {
        let (start, l) = self.lines[i];
        let mut out = Vec::new();
        let mut pos = 0;
        while let Some(off) = l[pos..].find(|c: char| !c.is_whitespace()) {
            let at = pos + off;
            let rest = &l[at..];
            let q = rest.chars().next().filter(|c| *c == '\'' || *c == '"');
            let len = match q.and_then(|q| rest[1..].find(q)) {
                Some(close) => close + 2,
                None => rest.find(char::is_whitespace).unwrap_or(rest.len()),
            };
            let t = &l[at..at + len];
            pos = at + len;
            out.push(Token { text: t, line: i + 1, col: l[..at].chars().count() + 1, span: start + at..start + at + t.len() });
        }
        out
    }

    /// The value token of the line whose second token is `label`.
    pub(super) fn find(&self, label: &str) -> Option<Token<'a>> {
        (0..self.lines.len()).find_map(|i| {
            let t = self.tokens(i);
            (t.len() >= 2 && t[1].text.trim_end_matches(':') == label).then(|| t[0].clone())
        })
    }

    /// Line `i` is one more row of a table of `columns` numbers.
    pub(super) fn is_number_row(&self, i: usize, columns: usize) -> bool {
        let t = self.tokens(i);
        t.len() == columns && t.iter().all(|x| self.number("", x).is_ok())
    }

    /// An error at token `at`, or at the end of the file when there is none.
    pub(super) fn error(&self, kind: BladeErrorKind, key: &str, at: Option<&Token>, message: impl Into<String>) -> BladeError {
        let (line, col, span) = match at {
            Some(t) => (t.line, t.col, t.span.clone()),
            None => (self.lines.len().max(1), 1, self.src.len()..self.src.len()),
        };
        BladeError::new(kind, key, message).at(line, col, span).in_file(self.file.clone())
    }

    /// A broken rule of [`geometry`] as an error at token `at`.
    pub(super) fn fault(&self, key: &str, at: Option<&Token>, f: Fault) -> BladeError {
        self.error(f.kind, key, at, f.message).with_hint(f.hint)
    }

    /// Token `t` as a finite number (the value of `key`).
    pub(super) fn number(&self, key: &str, t: &Token) -> Result<f64, BladeError> {
        let s = t.text.trim_matches(['\'', '"']).replace(['d', 'D'], "e");
        match s.parse::<f64>() {
            Ok(x) => geometry::finite(Value::key(x)).map_err(|f| self.fault(key, Some(t), f)),
            Err(_) => {
                Err(self.error(BladeErrorKind::WrongType, key, Some(t), format!("expected a number for `{key}`, found `{}`", t.text)))
            }
        }
    }

    /// An OpenFAST table: the header line holding column `first`, a units
    /// line, then `n` rows (`count` names the count, `count_at` its token),
    /// every column in `known`, those of `need` present, each row a number
    /// per column, and no more numeric rows after them.
    pub(super) fn table(
        &self,
        first: &str,
        need: &[&str],
        known: &[&str],
        n: usize,
        count: &str,
        count_at: &Token,
    ) -> Result<Table<'a>, BladeError> {
        let head = (0..self.len()).find(|&i| self.tokens(i).iter().any(|t| t.text == first)).ok_or_else(|| {
            self.error(
                BladeErrorKind::MissingKey,
                first,
                None,
                format!("missing the distributed-properties table (a header line with {first})"),
            )
        })?;
        let header = self.tokens(head);
        let cols: Vec<String> = header.iter().map(|t| t.text.to_string()).collect();
        for want in need {
            if !cols.iter().any(|c| c == want) {
                return Err(self.error(
                    BladeErrorKind::MissingKey,
                    want,
                    header.first(),
                    format!("the distributed-properties table has no `{want}` column"),
                ));
            }
        }
        for (j, c) in cols.iter().enumerate() {
            if !known.contains(&c.as_str()) {
                return Err(self.error(
                    BladeErrorKind::UnknownKey,
                    c,
                    Some(&header[j]),
                    format!("unknown column `{c}` in the distributed-properties table"),
                ));
            }
        }
        // No more rows than lines, whatever the count says.
        let mut rows = Vec::with_capacity(n.min(self.len()));
        let mut i = head + 2;
        while rows.len() < n {
            if i >= self.len() {
                return Err(self.error(
                    BladeErrorKind::Stations,
                    count,
                    Some(count_at),
                    format!("{count} = {n}, but the table has only {} rows", rows.len()),
                ));
            }
            let t = self.tokens(i);
            i += 1;
            if t.is_empty() {
                continue;
            }
            if t.len() != cols.len() {
                return Err(self.error(
                    BladeErrorKind::Syntax,
                    &cols[t.len().min(cols.len() - 1)],
                    t.get(cols.len()).or(t.last()),
                    format!("this row has {} columns, the header {}", t.len(), cols.len()),
                ));
            }
            let v = cols.iter().zip(&t).map(|(c, tok)| self.number(c, tok)).collect::<Result<Vec<f64>, _>>()?;
            rows.push((v, t));
        }
        while i < self.len() && self.is_blank(i) {
            i += 1;
        }
        if i < self.len() && self.is_number_row(i, cols.len()) {
            return Err(self.error(
                BladeErrorKind::Stations,
                count,
                Some(count_at),
                format!("{count} = {n}, but the table has more rows (line {} is one)", i + 1),
            ));
        }
        Ok(Table { cols, rows })
    }
}

/// An OpenFAST table read by [`Lines::table`]: its columns and its rows
/// (values and their tokens).
pub(super) struct Table<'a> {
    pub(super) cols: Vec<String>,
    pub(super) rows: Vec<(Vec<f64>, Vec<Token<'a>>)>,
}

impl Table<'_> {
    /// The index of column `name`.
    pub(super) fn col(&self, name: &str) -> Option<usize> {
        self.cols.iter().position(|c| c == name)
    }
}
