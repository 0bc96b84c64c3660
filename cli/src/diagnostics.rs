//! Rendering of user-input diagnostics: `file:line:col`, the underlined
//! source and a hint, via miette (no colours, so output is stable for
//! golden tests and logs).

use auxblade_grammar::{Diagnostic, Severity};
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report};

fn handler() -> GraphicalReportHandler {
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor()).with_width(100).with_wrap_lines(false)
}

/// Render one diagnostic against its source text.
pub fn render(name: &str, src: &str, d: &Diagnostic) -> String {
    let (line, col) = auxblade_grammar::LineIndex::new(src).line_col(src, d.span.start);
    let sev = match d.severity {
        Severity::Error => miette::Severity::Error,
        Severity::Warning => miette::Severity::Warning,
    };
    let len = d.span.end.saturating_sub(d.span.start);
    let mut md = MietteDiagnostic::new(format!("{name}:{line}:{col}: {}", d.message))
        .with_code(d.code.as_str())
        .with_severity(sev)
        .with_label(LabeledSpan::new(Some(d.label.clone()).filter(|l| !l.is_empty()), d.span.start, len));
    if let Some(h) = &d.help {
        md = md.with_help(h.clone());
    }
    let report = Report::new(md).with_source_code(NamedSource::new(name, src.to_string()));
    let mut out = String::new();
    let _ = handler().render_report(&mut out, report.as_ref());
    out
}

/// Render a plain error that points at a byte range of a source text (for
/// run-time errors that name a condition).
pub fn render_at(
    name: &str,
    src: &str,
    code: auxblade_grammar::Code,
    span: (usize, usize),
    message: &str,
    label: &str,
    help: Option<&str>,
) -> String {
    let d = Diagnostic {
        severity: Severity::Error,
        code,
        message: message.to_string(),
        span: auxblade_grammar::Span::new(span.0, span.1),
        label: label.to_string(),
        help: help.map(str::to_string),
    };
    render(name, src, &d)
}
