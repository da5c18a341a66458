//! The SVG of a kinematic-chain run (`qrrt chain --svg`): the horn's walls, and the chain
//! along the solution path, from the start (blue) through faded intermediate poses to the
//! goal (green). `linear` interpolates the poses straight (the linear space) rather than
//! the short way round.

use qrrt_kernel::space::chain::{ChainState, KinematicChain};

/// Poses drawn along the path, the start and goal included.
const POSES: usize = 48;

fn polyline(
    chain: &KinematicChain,
    s: &ChainState,
    scale: f64,
    colour: &str,
    width: f64,
    opacity: f64,
) -> String {
    let pts: Vec<String> = chain
        .joints(s)
        .iter()
        .take(chain.links() + 1)
        .map(|&(x, y)| format!("{:.2},{:.2}", f64::from(x) * scale, -f64::from(y) * scale))
        .collect();
    format!(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{width}\" stroke-opacity=\"{opacity}\" stroke-linejoin=\"round\"/>\n",
        pts.join(" ")
    )
}

/// The drawing of `path` (start to goal; empty for an unsolved run, which draws the start and
/// goal only) in the chain's horn, titled `title`.
pub fn chain_svg(chain: &KinematicChain, linear: bool, path: &[ChainState], title: &str) -> String {
    let scale = 300.0;
    let mut body = String::new();
    for e in chain.environment() {
        body += &format!(
            "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"black\" stroke-width=\"3\"/>\n",
            f64::from(e.x0) * scale,
            -f64::from(e.y0) * scale,
            f64::from(e.x1) * scale,
            -f64::from(e.y1) * scale
        );
    }
    // Poses evenly spaced in chain distance along the path.
    let dist = |a: &ChainState, b: &ChainState| {
        if linear {
            chain.euclidean_distance(a, b)
        } else {
            chain.distance(a, b)
        }
    };
    let legs: Vec<f64> = path.windows(2).map(|w| f64::from(dist(&w[0], &w[1]))).collect();
    let total: f64 = legs.iter().sum();
    if path.len() >= 2 && total > 0.0 {
        for k in 1..POSES - 1 {
            let mut at = total * k as f64 / (POSES - 1) as f64;
            for (w, &len) in path.windows(2).zip(&legs) {
                if at <= len || len <= 0.0 {
                    let t = if len > 0.0 { (at / len) as f32 } else { 0.0 };
                    let t = t.clamp(0.0, 1.0);
                    let s =
                        if linear { chain.lerp(&w[0], &w[1], t) } else { chain.interpolate(&w[0], &w[1], t) };
                    body += &polyline(chain, &s, scale, "#888888", 1.2, 0.45);
                    break;
                }
                at -= len;
            }
        }
    }
    body += &polyline(chain, &chain.start(), scale, "#1f5fbf", 2.5, 1.0);
    body += &polyline(chain, &chain.goal(), scale, "#1a9641", 2.5, 1.0);
    let status = if path.is_empty() {
        "unsolved: start (blue) and goal (green)"
    } else {
        "start (blue), goal (green), path (grey)"
    };
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{:.0} {:.0} {:.0} {:.0}\" width=\"720\" height=\"720\">\n\
         <rect x=\"-360\" y=\"-380\" width=\"720\" height=\"720\" fill=\"white\"/>\n\
         <text x=\"-350\" y=\"-355\" font-family=\"sans-serif\" font-size=\"16\">{}</text>\n\
         <text x=\"-350\" y=\"-335\" font-family=\"sans-serif\" font-size=\"12\">{status}</text>\n{body}</svg>\n",
        -360.0,
        -380.0,
        720.0,
        720.0,
        xml_escape(title)
    )
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
