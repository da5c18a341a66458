//! A 3-D run drawn as three projections: the map seen from above (x-y), from the
//! front (x-z) and from the side (y-z). Each pixel of a projection is the share of blocked
//! voxels along the hidden axis (white free, black solid), and the tree or the path is drawn
//! over it in the same projection.

use crate::io::voxels::HostVoxels;
use std::fmt::Write as _;

/// Pixels per voxel of the largest side: each panel is about 320 pixels.
const PANEL: f64 = 320.0;
/// Gap between panels and around them, pixels.
const GAP: f64 = 24.0;

/// What to draw over the projections: tree edges (parent, child) and a path.
#[derive(Debug, Clone, Default)]
pub struct Overlay {
    /// Tree edges as point pairs.
    pub edges: Vec<([f32; 3], [f32; 3])>,
    /// The path, start to goal.
    pub path: Vec<[f32; 3]>,
    /// Start and goal markers.
    pub start: Option<[f32; 3]>,
    /// The goal marker.
    pub goal: Option<[f32; 3]>,
}

/// The SVG text of `grid` with `overlay`, titled `title`.
pub fn render(grid: &HostVoxels<3>, overlay: &Overlay, title: &str) -> String {
    let [x, y, z] = grid.dims();
    let side = f64::from(x.max(y).max(z).max(1));
    let scale = PANEL / side;
    let views: [(usize, usize, &str); 3] =
        [(0, 1, "top: x right, y down"), (0, 2, "front: x right, z down"), (1, 2, "side: y right, z down")];
    let dims = [x, y, z];
    let width = GAP + views.iter().map(|&(a, _, _)| f64::from(dims[a]) * scale + GAP).sum::<f64>();
    let height = GAP * 2.0 + PANEL + 20.0;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{GAP}\" y=\"16\" font-size=\"14\">{}</text>\n",
        escape(title)
    );
    let mut left = GAP;
    for &(a, b, label) in &views {
        let (w, h) = (dims[a], dims[b]);
        let hidden = 3 - a - b;
        let depth = dims[hidden];
        let top = GAP + 20.0;
        let _ = writeln!(s, "<g transform=\"translate({left:.1},{top:.1})\">");
        let _ = writeln!(s, "<text x=\"0\" y=\"-6\">{label}</text>");
        for v in 0..h {
            for u in 0..w {
                let mut blocked = 0u32;
                for k in 0..depth {
                    let mut cell = [0i64; 3];
                    cell[a] = i64::from(u);
                    cell[b] = i64::from(v);
                    cell[hidden] = i64::from(k);
                    blocked += u32::from(!grid.is_free(&cell));
                }
                if blocked > 0 {
                    let shade = 255 - (255 * blocked / depth.max(1)).min(255);
                    let _ = writeln!(
                        s,
                        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"rgb({shade},{shade},{shade})\"/>",
                        f64::from(u) * scale,
                        f64::from(v) * scale,
                        scale + 0.05,
                        scale + 0.05
                    );
                }
            }
        }
        let px = |p: &[f32; 3]| (f64::from(p[a]) * scale, f64::from(p[b]) * scale);
        for (p, q) in &overlay.edges {
            let ((x1, y1), (x2, y2)) = (px(p), px(q));
            let _ = writeln!(
                s,
                "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"rgb(30,136,229)\" stroke-width=\"1\"/>"
            );
        }
        if overlay.path.len() > 1 {
            let pts: Vec<String> =
                overlay.path.iter().map(&px).map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"rgb(216,27,96)\" stroke-width=\"2\"/>",
                pts.join(" ")
            );
        }
        for (p, color) in [(overlay.start, "rgb(0,137,123)"), (overlay.goal, "rgb(255,152,0)")] {
            if let Some(p) = p {
                let (cx, cy) = px(&p);
                let _ = writeln!(s, "<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"4\" fill=\"{color}\"/>");
            }
        }
        let _ = writeln!(
            s,
            "<rect x=\"0\" y=\"0\" width=\"{:.2}\" height=\"{:.2}\" fill=\"none\" stroke=\"black\"/>\n</g>",
            f64::from(w) * scale,
            f64::from(h) * scale
        );
        left += f64::from(w) * scale + GAP;
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::voxels::voxels;

    #[test]
    fn projections_shade_by_depth_and_draw_the_path() {
        let mut g = voxels([4, 3, 2]).unwrap();
        g.set_blocked(&[1, 1, 0], true).unwrap();
        let o = Overlay {
            path: vec![[0.5, 0.5, 0.5], [3.5, 2.5, 1.5]],
            start: Some([0.5, 0.5, 0.5]),
            ..Overlay::default()
        };
        let svg = render(&g, &o, "a <test>");
        // One voxel of 2 along z is half grey from the top; of 3 along y a third from the front.
        assert!(svg.contains("fill=\"rgb(128,128,128)\""), "{svg}");
        assert!(svg.contains("fill=\"rgb(170,170,170)\""), "{svg}");
        assert_eq!(svg.matches("<polyline").count(), 3);
        assert!(svg.contains("a &lt;test&gt;"));
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}
