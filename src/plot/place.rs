//! Label placement without overlap: each label goes to the first free spot among candidates
//! around its point (right, left, above, below, then the diagonals, farther out ring by
//! ring), free meaning inside the plotting area and clear of every marker and every label
//! already placed. A label set away from its point gets a thin leader line.

/// A box in pixels: left, top, right, bottom.
pub(crate) type Rect = (i32, i32, i32, i32);

fn overlaps(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

impl Placed {
    /// Where the leader line from `anchor` meets the label's box of `size`: the side of the
    /// box nearest the point, at the text's middle height.
    pub fn leader_end(&self, anchor: (i32, i32), size: (i32, i32)) -> (i32, i32) {
        (anchor.0.clamp(self.at.0, self.at.0 + size.0), self.at.1 + size.1 / 2)
    }
}

/// How many rings of candidates out from its point a label is tried at.
const RINGS: i32 = 12;

/// Places labels one after the other.
pub(crate) struct Placer {
    bounds: Rect,
    taken: Vec<Rect>,
}

/// Where a label went: the top-left corner of its box, and whether it needs a leader line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Placed {
    pub at: (i32, i32),
    pub leader: bool,
}

impl Placer {
    /// A placer within `bounds`, the markers (centre, radius) already taken.
    pub fn new(bounds: Rect, markers: impl IntoIterator<Item = ((i32, i32), i32)>) -> Self {
        let taken = markers.into_iter().map(|((x, y), r)| (x - r, y - r, x + r, y + r)).collect();
        Self { bounds, taken }
    }

    /// Places a label of `size` (w, h) near `anchor`; the nearest free candidate, or the
    /// least crowded one when none is free.
    pub fn place(&mut self, anchor: (i32, i32), size: (i32, i32)) -> Placed {
        self.search(anchor, size, RINGS, true).unwrap_or(Placed { at: anchor, leader: false })
    }

    /// Places a label of `size` near `anchor` on a free spot at most `rings` rings out, or
    /// nowhere (`None`, nothing taken): for a label the plot can do without.
    pub fn place_free(&mut self, anchor: (i32, i32), size: (i32, i32), rings: i32) -> Option<Placed> {
        self.search(anchor, size, rings.min(RINGS), false)
    }

    /// The nearest free candidate within `rings` rings, taken; else, when `crowded`, the
    /// least crowded one.
    fn search(&mut self, anchor: (i32, i32), size: (i32, i32), rings: i32, crowded: bool) -> Option<Placed> {
        let (w, h) = size;
        let gap = 10;
        let mut best: Option<(usize, Rect, bool)> = None;
        for ring in 0..rings {
            let d = ring * (h + 2);
            let candidates = [
                (anchor.0 + gap + d / 2, anchor.1 - h / 2),
                (anchor.0 - gap - w - d / 2, anchor.1 - h / 2),
                (anchor.0 - w / 2, anchor.1 - gap - h - d),
                (anchor.0 - w / 2, anchor.1 + gap + d),
                (anchor.0 + gap, anchor.1 - gap - h - d),
                (anchor.0 + gap, anchor.1 + gap + d),
                (anchor.0 - gap - w, anchor.1 - gap - h - d),
                (anchor.0 - gap - w, anchor.1 + gap + d),
            ];
            for (x, y) in candidates {
                let rect = (x, y, x + w, y + h);
                let inside = rect.0 >= self.bounds.0
                    && rect.1 >= self.bounds.1
                    && rect.2 <= self.bounds.2
                    && rect.3 <= self.bounds.3;
                if !inside {
                    continue;
                }
                let clashes = self.taken.iter().filter(|t| overlaps(**t, rect)).count();
                if clashes == 0 {
                    self.taken.push(rect);
                    return Some(Placed { at: (x, y), leader: ring > 0 });
                }
                if best.is_none_or(|b| clashes < b.0) {
                    best = Some((clashes, rect, ring > 0));
                }
            }
        }
        if !crowded {
            return None;
        }
        let (_, rect, leader) =
            best.unwrap_or((0, (anchor.0 + gap, anchor.1 - h / 2, anchor.0 + gap + w, anchor.1 + h / 2), false));
        self.taken.push(rect);
        Some(Placed { at: (rect.0, rect.1), leader })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crowded_labels_never_overlap_and_stay_inside() {
        let bounds = (0, 0, 1000, 700);
        // twelve points in a tight cluster, two at the right edge, one at a corner
        let mut anchors: Vec<(i32, i32)> = (0..12).map(|i| (300 + 3 * (i % 4), 400 + 4 * (i / 4))).collect();
        anchors.extend([(995, 200), (995, 205), (2, 2)]);
        let mut placer = Placer::new(bounds, anchors.iter().map(|&a| (a, 7)));
        let size = (180, 20);
        let boxes: Vec<Rect> = anchors
            .iter()
            .map(|&a| {
                let p = placer.place(a, size);
                (p.at.0, p.at.1, p.at.0 + size.0, p.at.1 + size.1)
            })
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(a.0 >= 0 && a.1 >= 0 && a.2 <= 1000 && a.3 <= 700, "label {i} leaves the area: {a:?}");
            for (j, b) in boxes.iter().enumerate().skip(i + 1) {
                assert!(!overlaps(*a, *b), "labels {i} and {j} overlap: {a:?} {b:?}");
            }
            for (k, m) in anchors.iter().enumerate() {
                assert!(!overlaps(*a, (m.0 - 7, m.1 - 7, m.0 + 7, m.1 + 7)), "label {i} covers marker {k}");
            }
        }
    }

    /// A label with no free spot near its point is left out, taking nothing.
    #[test]
    fn a_label_without_room_is_left_out() {
        let mut placer = Placer::new((0, 0, 200, 40), [((100, 20), 7)]);
        assert_eq!(placer.place_free((100, 20), (80, 18), 2), Some(Placed { at: (110, 11), leader: false }));
        assert_eq!(placer.place_free((100, 20), (80, 18), 2), Some(Placed { at: (10, 11), leader: false }));
        assert_eq!(placer.place_free((100, 20), (80, 18), 2), None);
    }

    /// A leader line ends on the label's side nearest its point: the right side of a label
    /// to the left, the left side of one to the right, the point's x below or above.
    #[test]
    fn leaders_end_on_the_near_side() {
        let size = (80, 18);
        let at = |x, y| Placed { at: (x, y), leader: true };
        assert_eq!(at(300, 95).leader_end((500, 100), size), (380, 104));
        assert_eq!(at(540, 95).leader_end((500, 100), size), (540, 104));
        assert_eq!(at(460, 140).leader_end((500, 100), size), (500, 149));
    }

    #[test]
    fn a_lone_label_sits_right_of_its_point() {
        let mut placer = Placer::new((0, 0, 1000, 700), [((500, 300), 7)]);
        assert_eq!(placer.place((500, 300), (100, 20)), Placed { at: (510, 290), leader: false });
    }
}
