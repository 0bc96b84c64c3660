//! A generated `.aux` file of a given size, shared by the robustness test
//! in `scaling.rs` and by `benches/compile.rs` (which includes this file).

/// A valid `.aux` file of about `bytes` bytes mixing every kind of bulk:
/// many parameters with long names, long comments, long lines of
/// `;`-separated statements, long expressions and many `at` blocks.
pub(crate) fn generated(bytes: usize) -> String {
    let mut s = String::with_capacity(bytes + 20_000);
    let long_name = |i: usize| format!("p{i}_{}", "q".repeat(200));
    let mut i = 0;
    while s.len() < bytes {
        // A parameter with a long name and a comment.
        s.push_str(&format!("param {} = {i}.5 deg  # parameter {i}\n", long_name(i)));
        s.push_str(&format!("param k{i} = 1e3 * {i}\n"));
        // A long comment line.
        s.push_str("# ");
        s.push_str(&"long comment (with [brackets] and ^ - + signs) ".repeat(40));
        s.push('\n');
        // A block with a long line of short statements.
        s.push_str(&format!("at x = {}:\n  ", (i % 10) as f64 * 0.1));
        for _ in 0..60 {
            s.push_str("w' = 0; ");
        }
        s.push('\n');
        // A long expression (within the nesting limit) using the parameters.
        s.push_str("  M_eta + ");
        for j in 0..40 {
            let p = i.saturating_sub(j);
            s.push_str(&format!("k{p} * w' + {} * dot(phi) + ", long_name(p)));
        }
        s.push_str("0 = 0\n");
        s.push_str(&format!("  spring k{i} on w'; damper -k{i} on phi; mass 2 on v'\n"));
        i += 1;
    }
    s
}
