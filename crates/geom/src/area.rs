//! The thesis's own area method (Hunt 1998, ch. 5 §3, fig. 13), kept to
//! check the exact formula against and to show how the original planner
//! worked.

use crate::vec2::Vec2;

/// Area of a closed vertex ring by the method of thesis fig. 13.
///
/// The axes are moved to the polygon's base (the lowest y and the leftmost
/// x of its bounding rectangle). Starting at the leftmost vertex and going
/// round the ring, the area between each edge and the x-axis (a trapezoid)
/// is *added* when the edge runs towards larger x and *subtracted* when it
/// runs back. The running total is the enclosed area up to sign (its sign
/// depends on the direction of travel and on whether y points up or down,
/// as on the thesis's PC screen), so its magnitude is returned.
///
/// This is the trapezoid form of the shoelace formula; [`crate::Polygon::area`]
/// uses the exact shoelace form and the tests check that both agree.
pub fn thesis_area(vertices: &[Vec2]) -> f64 {
    let n = vertices.len();
    if n < 3 {
        return 0.0;
    }
    let base_x = vertices.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    let base_y = vertices.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let start = (0..n)
        .min_by(|&i, &j| vertices[i].x.total_cmp(&vertices[j].x))
        .unwrap_or(0);
    let mut total = 0.0;
    for k in 0..n {
        let p = vertices[(start + k) % n] - Vec2::new(base_x, base_y);
        let q = vertices[(start + k + 1) % n] - Vec2::new(base_x, base_y);
        let under = (q.x - p.x).abs() * (p.y + q.y) / 2.0;
        if q.x > p.x {
            total += under;
        } else {
            total -= under;
        }
    }
    total.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_area_of_a_unit_square_and_an_l() {
        let sq = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        assert_eq!(thesis_area(&sq), 1.0);
        let l = [
            Vec2::new(5.0, 5.0),
            Vec2::new(7.0, 5.0),
            Vec2::new(7.0, 6.0),
            Vec2::new(6.0, 6.0),
            Vec2::new(6.0, 7.0),
            Vec2::new(5.0, 7.0),
        ];
        assert!((thesis_area(&l) - 3.0).abs() < 1e-12);
        let mut rev = l;
        rev.reverse();
        assert!((thesis_area(&rev) - 3.0).abs() < 1e-12);
    }
}
