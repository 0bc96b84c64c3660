//! Rendering of user-input diagnostics: `file:line:col`, the underlined
//! source and a hint, via miette (no colours, so output is stable for
//! golden tests and logs).

use auxblade::model::io::BladeFormat;
use auxblade_grammar::{Diagnostic, Severity};
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report};

/// The stable code a rendered diagnostic carries: the condition language's
/// ([`auxblade_grammar::Code`], `aux::…`) or a blade file's, by its format
/// ([`BladeFormat::code`], `blade::…`).
pub trait DiagnosticCode {
    fn code(&self) -> &'static str;
}

impl DiagnosticCode for auxblade_grammar::Code {
    fn code(&self) -> &'static str {
        self.as_str()
    }
}

impl DiagnosticCode for BladeFormat {
    fn code(&self) -> &'static str {
        BladeFormat::code(*self)
    }
}

fn handler() -> GraphicalReportHandler {
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor()).with_width(100).with_wrap_lines(false)
}

/// Render one diagnostic against its source text.
pub fn render(name: &str, src: &str, d: &Diagnostic) -> String {
    let span = (d.span.start, d.span.end);
    render_parts(name, src, &d.code, d.severity, span, &d.message, &d.label, d.help.as_deref())
}

/// Render a plain error that points at a byte range of a source text: a
/// run-time error that names a condition, or an error in a blade file.
pub fn render_at(
    name: &str,
    src: &str,
    code: impl DiagnosticCode,
    span: (usize, usize),
    message: &str,
    label: &str,
    help: Option<&str>,
) -> String {
    render_parts(name, src, &code, Severity::Error, span, message, label, help)
}

#[allow(clippy::too_many_arguments)]
fn render_parts(
    name: &str,
    src: &str,
    code: &dyn DiagnosticCode,
    severity: Severity,
    span: (usize, usize),
    message: &str,
    label: &str,
    help: Option<&str>,
) -> String {
    let (line, col) = auxblade_grammar::LineIndex::new(src).line_col(src, span.0);
    let sev = match severity {
        Severity::Error => miette::Severity::Error,
        Severity::Warning => miette::Severity::Warning,
    };
    let len = span.1.saturating_sub(span.0);
    let mut md = MietteDiagnostic::new(format!("{name}:{line}:{col}: {message}")).with_code(code.code()).with_severity(sev);
    if let Some(h) = help {
        md = md.with_help(h.to_string());
    }
    // The source shown under the message: the file, or around a very long
    // line (or one with control characters) only an escaped window of it,
    // so that a 3 MB line gives a short message.
    let (shown, start, len) = window(src, span.0, len);
    let windowed = start != span.0 || shown.len() != src.len();
    md = md.with_labels([LabeledSpan::new(Some(label.to_string()).filter(|l| !l.is_empty()), start, len)]);
    let source_name = if windowed { format!("excerpt of {name} line {line}") } else { name.to_string() };
    let report = Report::new(md).with_source_code(NamedSource::new(source_name, shown));
    let mut out = String::new();
    let _ = handler().render_report(&mut out, report.as_ref());
    out
}

/// Longest source line rendered as it is.
const MAX_LINE: usize = 300;

/// The text to render and the span in it: `src` itself, or, when the line
/// holding `start` is longer than [`MAX_LINE`] bytes or holds control
/// characters, an escaped window of about 60 characters either side.
fn window(src: &str, start: usize, len: usize) -> (String, usize, usize) {
    let start = start.min(src.len());
    let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = src[start..].find('\n').map_or(src.len(), |i| start + i);
    let line = &src[line_start..line_end];
    if line.len() <= MAX_LINE && !line.chars().any(|c| c.is_control() && c != '\t' && c != '\r') {
        return (src.to_string(), start, len);
    }
    let floor = |mut i: usize| {
        while !src.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let a = floor(start.saturating_sub(60).max(line_start));
    let b = floor((start + len.min(60) + 60).min(line_end));
    let esc = auxblade_grammar::diag::escape_controls;
    let before = esc(&src[a..start]);
    let marked = esc(&src[start..floor((start + len).min(b).max(start))]);
    let lead = if a > line_start { "…" } else { "" };
    let tail = if b < line_end { "…" } else { "" };
    let text = format!("{lead}{before}{marked}{}{tail}", esc(&src[floor((start + len).min(b).max(start))..b]));
    (text, lead.len() + before.len(), marked.len().max(1))
}
