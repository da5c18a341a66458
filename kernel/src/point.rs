//! Points of the continuous configuration space `[0, W) x [0, H)` (SPEC 1), and the two distances
//! of the nearest-parent search (paper section IV-A).

/// A point `(x, y)`; `x` is the column axis, `y` the row axis (SPEC section 1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Point {
    /// Column coordinate.
    pub x: f32,
    /// Row coordinate.
    pub y: f32,
}

impl Point {
    /// The point `(x, y)`.
    #[inline]
    pub const fn new(x: f32, y: f32) -> Self {
        Point { x, y }
    }

    /// Squared Euclidean distance (the default nearest-parent metric, paper section IV-A).
    #[inline]
    pub fn dist2(self, o: Point) -> f32 {
        let dx = self.x - o.x;
        let dy = self.y - o.y;
        dx * dx + dy * dy
    }

    /// L1 (Manhattan) distance (the authors' code; paper section V-D).
    #[inline]
    pub fn dist_l1(self, o: Point) -> f32 {
        crate::math::abs(self.x - o.x) + crate::math::abs(self.y - o.y)
    }
}
