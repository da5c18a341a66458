//! SVG pictures of a lattice with a tree (and a bidirectional planner's goal tree), root,
//! goal and path.

use crate::io::maps::HostLattice;
use crate::planning::PlanReport;
use crate::reference::expm_apply;
use std::fmt::Write;

/// How tree edges are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Edges {
    /// The LTI curves of the closed loop `A - B K` (in `f64`).
    Lti([[f64; 2]; 2]),
    /// Straight legs (q-FPS).
    Straight,
}

/// The points an edge is drawn through: its LTI curve `x(s) = t + exp(M s)(p - t)` (steps of
/// 0.02 in `s`, until within 0.01 cells of `t`), or the straight leg.
pub fn curve(from: [f32; 2], to: [f32; 2], edges: Edges) -> Vec<(f64, f64)> {
    let (p, t) = ((from[0] as f64, from[1] as f64), (to[0] as f64, to[1] as f64));
    let Edges::Lti(m) = edges else {
        return vec![p, t];
    };
    // The LTI curve x(s) = t + exp(M s)(p - t), drawn until it is within 0.01 cells of t.
    let e0 = (p.0 - t.0, p.1 - t.1);
    let mut pts = vec![p];
    let mut s = 0.0;
    for _ in 0..400 {
        s += 0.02;
        let e = expm_apply(m, s, e0);
        pts.push((t.0 + e.0, t.1 + e.1));
        if e.0.hypot(e.1) < 0.01 {
            break;
        }
    }
    pts.push(t);
    pts
}

/// Render the lattice and the plan: blocked cells black, tree edges (the actual LTI curves of
/// `edges`, or straight legs for q-FPS) grey, nodes dark blue, the path orange, root green,
/// goal red.
pub fn render(lattice: &HostLattice, report: &PlanReport, edges: Edges) -> String {
    render_shaded(lattice, report, edges, &[], false)
}

/// [`render`], with the free cells whose row-major index is `true` in `shade` (for example
/// the largest component) shaded light blue.
/// With `axes`, a frame, ticks and labels in cells around the map (x to the right, y down,
/// as the map's rows are numbered).
pub fn render_shaded(
    lattice: &HostLattice,
    report: &PlanReport,
    edges: Edges,
    shade: &[bool],
    axes: bool,
) -> String {
    let (w, h) = (lattice.width(), lattice.height());
    let scale = (900.0 / w.max(h) as f64).clamp(3.0, 40.0);
    let mut s = String::new();
    if axes {
        // Room for the labels: 4.5 cells left and below, 1 above and right.
        let (left, top, right, bottom) = (4.5, 1.0, 1.0, 4.5);
        let (vw, vh) = (f64::from(w) + left + right, f64::from(h) + top + bottom);
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="{} {} {vw} {vh}">"#,
            vw * scale,
            vh * scale,
            -left,
            -top
        );
        let _ = write!(s, r#"<rect x="{}" y="{}" width="{vw}" height="{vh}" fill="white"/>"#, -left, -top);
    } else {
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {w} {h}">"#,
            w as f64 * scale,
            h as f64 * scale
        );
    }
    let _ = write!(
        s,
        r##"<rect width="{w}" height="{h}" fill="white"/><g fill="#444" shape-rendering="crispEdges">"##
    );
    for y in 0..h {
        let mut x = 0;
        while x < w {
            if lattice.is_blocked(i64::from(x), i64::from(y)) {
                let start = x;
                while x < w && lattice.is_blocked(i64::from(x), i64::from(y)) {
                    x += 1;
                }
                let _ = write!(s, r#"<rect x="{start}" y="{y}" width="{}" height="1"/>"#, x - start);
            } else {
                x += 1;
            }
        }
    }
    s.push_str("</g>");
    if shade.iter().any(|&b| b) {
        s.push_str(r##"<g fill="#bbdefb" shape-rendering="crispEdges">"##);
        for (i, _) in shade.iter().enumerate().filter(|(_, &b)| b) {
            let (x, y) = (i % w as usize, i / w as usize);
            let _ = write!(s, r#"<rect x="{x}" y="{y}" width="1" height="1"/>"#);
        }
        s.push_str("</g>");
    }
    let edges = if report.algorithm == crate::planning::Algo::Qfps { Edges::Straight } else { edges };
    let line =
        |pts: &[(f64, f64)]| pts.iter().map(|(x, y)| format!("{x:.3},{y:.3}")).collect::<Vec<_>>().join(" ");
    let stroke = 2.5 / scale;
    let _ = write!(s, r##"<g fill="none" stroke="#1e88e5" stroke-width="{stroke:.4}">"##);
    for (i, &p) in report.parents.iter().enumerate().skip(1) {
        if let (Some(&a), Some(&b)) = (report.nodes.get(p as usize), report.nodes.get(i)) {
            let _ = write!(s, r#"<polyline points="{}"/>"#, line(&curve(a, b, edges)));
        }
    }
    s.push_str("</g>");
    // A bidirectional planner's goal tree, each edge drawn as the robot drives it: from the
    // child to its parent (SPEC 6).
    if let (Some(nodes), Some(parents)) = (&report.goal_nodes, &report.goal_parents) {
        let _ = write!(s, r##"<g fill="none" stroke="#8e24aa" stroke-width="{stroke:.4}">"##);
        for (i, &p) in parents.iter().enumerate().skip(1) {
            if let (Some(&a), Some(&b)) = (nodes.get(i), nodes.get(p as usize)) {
                let _ = write!(s, r#"<polyline points="{}"/>"#, line(&curve(a, b, edges)));
            }
        }
        s.push_str("</g>");
    }
    if let Some(path) = &report.path {
        let mut pts = Vec::new();
        for pair in path.windows(2) {
            pts.extend(curve(pair[0], pair[1], edges));
        }
        let _ = write!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#f80" stroke-width="{:.4}"/>"##,
            line(&pts),
            3.0 / scale
        );
    }
    let r = (3.0 / scale).max(0.12);
    for n in report.nodes.iter().skip(1) {
        let _ = write!(s, r##"<circle cx="{}" cy="{}" r="{r:.3}" fill="#0d47a1"/>"##, n[0], n[1]);
    }
    if let Some(root) = report.nodes.first() {
        let _ = write!(s, r##"<circle cx="{}" cy="{}" r="{:.3}" fill="#0a0"/>"##, root[0], root[1], r * 1.8);
    }
    if let Some(g) = report.goal {
        let _ = write!(s, r##"<circle cx="{}" cy="{}" r="{:.3}" fill="#d00"/>"##, g[0], g[1], r * 1.8);
    }
    if axes {
        draw_axes(&mut s, w, h);
    }
    s.push_str("</svg>\n");
    s
}

/// A frame around the `w x h` map, a tick every 8 cells (16 above 64 cells) on both axes with
/// its number, and the axis titles, all in cell units.
fn draw_axes(s: &mut String, w: u32, h: u32) {
    let step = if w.max(h) > 64 { 16 } else { 8 };
    let _ = write!(
        s,
        r#"<rect x="0" y="0" width="{w}" height="{h}" fill="none" stroke="black" stroke-width="0.08"/>"#
    );
    s.push_str(r#"<g stroke="black" stroke-width="0.08">"#);
    for x in (0..=w).step_by(step as usize) {
        let _ = write!(s, r#"<line x1="{x}" y1="{h}" x2="{x}" y2="{}"/>"#, f64::from(h) + 0.6);
    }
    for y in (0..=h).step_by(step as usize) {
        let _ = write!(s, r#"<line x1="0" y1="{y}" x2="-0.6" y2="{y}"/>"#);
    }
    s.push_str("</g>");
    s.push_str(r#"<g font-family="sans-serif" font-size="1.1" fill="black">"#);
    for x in (0..=w).step_by(step as usize) {
        let _ = write!(s, r#"<text x="{x}" y="{}" text-anchor="middle">{x}</text>"#, f64::from(h) + 1.9);
    }
    for y in (0..=h).step_by(step as usize) {
        let _ = write!(s, r#"<text x="-0.9" y="{}" text-anchor="end">{y}</text>"#, f64::from(y) + 0.4);
    }
    let _ = write!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">x (cells)</text>"#,
        f64::from(w) / 2.0,
        f64::from(h) + 3.6
    );
    let _ = write!(
        s,
        r#"<text x="-3.6" y="{}" text-anchor="middle" transform="rotate(-90 -3.6 {})">y (cells)</text>"#,
        f64::from(h) / 2.0,
        f64::from(h) / 2.0
    );
    s.push_str("</g>");
}
