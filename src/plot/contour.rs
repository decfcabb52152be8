//! Contour lines of a gridded field by marching squares, in index coordinates (x = column,
//! y = row), for the ISO 2631-1 comfort limits drawn over a heatmap. Cells with a missing
//! corner are skipped; saddles are resolved by the cell's mean.

use std::collections::HashMap;

/// A line segment between two points in index coordinates.
pub(crate) type Segment = ((f64, f64), (f64, f64));

/// The segments of the contour z = `level` of `z[row][col]`.
pub(crate) fn contour(z: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for r in 0..z.len().saturating_sub(1) {
        for c in 0..z[r].len().saturating_sub(1) {
            // Corners counter-clockwise from (c, r): 00, 10, 11, 01.
            let v = [z[r][c], z[r][c + 1], z[r + 1][c + 1], z[r + 1][c]];
            if v.iter().all(|x| x.is_finite()) {
                cell(&v, level, (c as f64, r as f64), &mut out);
            }
        }
    }
    out
}

fn cell(v: &[f64; 4], level: f64, (x, y): (f64, f64), out: &mut Vec<Segment>) {
    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let above = v.map(|z| z >= level);
    // Edge e joins corners e and e + 1: bottom, right, top, left.
    let cross = |e: usize| -> Option<(f64, f64)> {
        let (a, b) = (e, (e + 1) % 4);
        if above[a] == above[b] {
            return None;
        }
        let s = (level - v[a]) / (v[b] - v[a]);
        let (pa, pb) = (corner[a], corner[b]);
        Some((x + pa.0 + s * (pb.0 - pa.0), y + pa.1 + s * (pb.1 - pa.1)))
    };
    let hits: Vec<(usize, (f64, f64))> = (0..4).filter_map(|e| cross(e).map(|p| (e, p))).collect();
    match hits.len() {
        2 => out.push((hits[0].1, hits[1].1)),
        4 => {
            let centre_above = v.iter().sum::<f64>() / 4.0 >= level;
            let p = |e: usize| hits[e].1;
            if centre_above == above[0] {
                // 00 and 11 join through the centre: cut off corners 10 and 01.
                out.push((p(0), p(1)));
                out.push((p(2), p(3)));
            } else {
                out.push((p(3), p(0)));
                out.push((p(1), p(2)));
            }
        }
        _ => {}
    }
}

/// The connected pieces of a contour: segments that share an end point, grouped.
pub(crate) fn pieces(segments: &[Segment]) -> Vec<Vec<Segment>> {
    // Neighbouring cells compute a shared crossing from opposite corners: equal to rounding.
    let key = |p: (f64, f64)| ((p.0 * 1e7).round() as i64, (p.1 * 1e7).round() as i64);
    let mut parent: Vec<usize> = (0..segments.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut seen: HashMap<(i64, i64), usize> = HashMap::new();
    for (i, &(a, b)) in segments.iter().enumerate() {
        for p in [a, b] {
            if let Some(&j) = seen.get(&key(p)) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri] = rj;
            } else {
                seen.insert(key(p), i);
            }
        }
    }
    let mut groups: HashMap<usize, Vec<Segment>> = HashMap::new();
    for (i, &seg) in segments.iter().enumerate() {
        groups.entry(root(&mut parent, i)).or_default().push(seg);
    }
    let mut out: Vec<Vec<Segment>> = groups.into_values().collect();
    out.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].0.0.total_cmp(&b[0].0.0)));
    out
}

/// Where to write a contour's label: the midpoint of the middle segment along the direction
/// in which the piece extends most, relative to the grid's `size` (columns, rows).
pub(crate) fn label_point(segments: &[Segment], size: (usize, usize)) -> Option<(f64, f64)> {
    let mut mids: Vec<(f64, f64)> = segments.iter().map(|(a, b)| ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0)).collect();
    let extent = |f: fn(&(f64, f64)) -> f64| {
        let v = mids.iter().map(f);
        v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
    };
    let along_x = extent(|p| p.0) / size.0.max(1) as f64 >= extent(|p| p.1) / size.1.max(1) as f64;
    if along_x {
        mids.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    } else {
        mids.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
    }
    mids.get(mids.len() / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// z = x + y on a 4×4 grid: the contour z = 3 is the straight line x + y = 3.
    #[test]
    fn a_plane_gives_a_straight_contour() {
        let z: Vec<Vec<f64>> = (0..4).map(|r| (0..4).map(|c| f64::from(r + c)).collect()).collect();
        let segs = contour(&z, 2.5);
        assert!(!segs.is_empty());
        for (a, b) in &segs {
            assert_relative_eq!(a.0 + a.1, 2.5, epsilon = 1e-12);
            assert_relative_eq!(b.0 + b.1, 2.5, epsilon = 1e-12);
        }
        let (x, y) = label_point(&segs, (4, 4)).unwrap();
        assert_relative_eq!(x + y, 2.5, epsilon = 1e-12);
    }

    /// z = (x − 2)² on a 5×3 grid: the level 0.5 is two vertical lines, two pieces.
    #[test]
    fn separate_lines_are_separate_pieces() {
        let z: Vec<Vec<f64>> = (0..3).map(|_| (0..5).map(|c| (f64::from(c) - 2.0).powi(2)).collect()).collect();
        let segs = contour(&z, 0.5);
        let p = pieces(&segs);
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!(p[0].len() + p[1].len(), segs.len());
        let (x, y) = label_point(&p[0], (5, 3)).unwrap();
        assert!((x - 1.5).abs() < 1e-12 || (x - 2.5).abs() < 1e-12, "{x}");
        assert!((y - 1.0).abs() < 0.51, "a vertical line is labelled half way up: {y}");
    }

    #[test]
    fn missing_corners_and_saddles() {
        let z = vec![vec![0.0, f64::NAN], vec![1.0, 1.0]];
        assert!(contour(&z, 0.5).is_empty());
        let saddle = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        assert_eq!(contour(&saddle, 0.5).len(), 2);
        assert!(contour(&saddle, 2.0).is_empty());
    }
}
