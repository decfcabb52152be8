//! What every plot shares: the image size, the palette and text sizes, the title block, the
//! writing of one drawing as both PNG and SVG, and the clipping of curves that run off to
//! infinity (undamped resonances, nodes at η = 1).

use super::PlotError;
use super::font::FAMILY;
use super::output::Folder;
use plotters::chart::SeriesLabelStyle;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Size of every image [px].
pub(crate) const SIZE: (u32, u32) = (1200, 800);

/// What a drawing step returns; plotters' errors are generic in the backend.
pub(crate) type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A plot that can draw itself on any backend.
pub(crate) trait Figure {
    /// Draws on `root`, already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Line colours, in order (Tableau 10, distinguishable in print and for most colour-blind
/// readers when paired with the legend).
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The colour of a bound (dashed) and of the rings of rows not ok: none of the curves'
/// (the palette's red was both the u = 40 curve and the bounds).
pub(crate) const BOUND: RGBColor = RGBColor(25, 25, 25);

/// The colour of curve i.
pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A text style of the plots' font, in px.
pub(crate) fn text(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// Tick labels.
pub(crate) const TICK: f64 = 19.0;
/// Axis titles.
pub(crate) const AXIS: f64 = 22.0;
/// Legends and annotations.
pub(crate) const NOTE: f64 = 18.0;

/// Width of a legend's line sample [px].
pub(crate) const SAMPLE: i32 = 30;

/// The legend style of every plot, at `pos`.
pub(crate) fn legend<'a, 'b, 'c, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    labels: &'c mut SeriesLabelStyle<'a, 'b, DB, CT>,
    pos: SeriesLabelPosition,
) -> &'c mut SeriesLabelStyle<'a, 'b, DB, CT> {
    labels
        .position(pos)
        .label_font(text(NOTE))
        .background_style(WHITE.mix(0.88))
        .border_style(RGBColor(150, 150, 150))
        .legend_area_size(SAMPLE as u32 + 12)
        .margin(10)
}

/// The corner of a chart where a legend covers the fewest of `points` (given as fractions of
/// the x and y axes, 0 to 1), upper right on a tie.
pub(crate) fn quiet_corner(points: impl Iterator<Item = (f64, f64)>) -> SeriesLabelPosition {
    use SeriesLabelPosition::{LowerLeft, LowerRight, UpperLeft, UpperRight};
    let (w, h) = (0.38, 0.3);
    let corners =
        [(UpperRight, true, true), (UpperLeft, false, true), (LowerRight, true, false), (LowerLeft, false, false)];
    let mut counts = [0usize; 4];
    for (x, y) in points.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        for (k, &(_, right, upper)) in corners.iter().enumerate() {
            let in_x = if right { x >= 1.0 - w } else { x <= w };
            let in_y = if upper { y >= 1.0 - h } else { y <= h };
            counts[k] += usize::from(in_x && in_y && (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y));
        }
    }
    let best = (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0);
    corners.into_iter().nth(best).map_or(UpperRight, |c| c.0)
}

/// A legend's line sample in `style`.
pub(crate) fn sample_line(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + SAMPLE, y)], style)
}

/// Writes `fig` as `<stem>.png` and `<stem>.svg` in `folder`, each renamed to its name only
/// once both are drawn and whole; returns both paths.
pub(crate) fn save(fig: &impl Figure, folder: &Folder, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let png = folder.target(&format!("{stem}.png"))?;
    {
        // on an error, the backend is dropped (writing what it has) before `png` removes it
        let root = BitMapBackend::new(png.create()?, SIZE).into_drawing_area();
        render(fig, &root).map_err(|e| failed(png.path(), e))?;
    }
    png.check_png()?;
    let svg = folder.target(&format!("{stem}.svg"))?;
    let mut text = String::new();
    render(fig, &SVGBackend::with_string(&mut text, SIZE).into_drawing_area()).map_err(|e| failed(svg.path(), e))?;
    svg.write(text.as_bytes())?;
    Ok(vec![png.place()?, svg.place()?])
}

fn failed(path: &Path, e: Box<dyn std::error::Error>) -> PlotError {
    PlotError::Draw { path: path.to_path_buf(), message: e.to_string() }
}

fn render<DB: DrawingBackend>(fig: &impl Figure, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    fig.draw(root)?;
    root.present()?;
    Ok(())
}

/// Draws a title and a subtitle (wrapped to two lines at most) at the top of `root`; returns
/// the area below them.
/// A scatter or line chart filling `area`: room for the tick labels and the axis titles,
/// and the mesh in the plots' greys, drawn.
pub(crate) fn xy_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    (x, y): (super::axis::AxisCoord, super::axis::AxisCoord),
    (x_desc, y_desc): (&str, &str),
) -> Result<ChartContext<'a, DB, Cartesian2d<super::axis::AxisCoord, super::axis::AxisCoord>>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .margin_right(36)
        .x_label_area_size(64)
        .y_label_area_size(90)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(text(TICK))
        .axis_desc_style(text(AXIS))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(243, 243, 243))
        .draw()?;
    Ok(chart)
}

pub(crate) fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let width = root.dim_in_pixel().0 as i32 - 40;
    root.draw_text(title, &text(26.0), (20, 10))?;
    let style = text(NOTE).color(&RGBColor(70, 70, 70));
    let lines = wrap(subtitle, |s| root.estimate_text_size(s, &style).map(|(w, _)| w as i32 <= width).unwrap_or(true));
    let lines = shown(lines);
    for (k, line) in lines.iter().enumerate() {
        root.draw_text(line, &style, (20, 44 + 22 * k as i32))?;
    }
    let used = 44 + 22 * lines.len().max(1) as u32 + 6;
    Ok(root.split_vertically(used).1)
}

/// At most this many lines of subtitle.
const SUBTITLE_LINES: usize = 4;

/// The subtitle's lines drawn: every one up to [`SUBTITLE_LINES`]; beyond, the last shown
/// ends with "…" so that a cut is never silent.
fn shown(mut lines: Vec<String>) -> Vec<String> {
    if lines.len() > SUBTITLE_LINES {
        lines.truncate(SUBTITLE_LINES);
        if let Some(last) = lines.last_mut() {
            last.push_str(" …");
        }
    }
    lines
}

/// Splits `s` into lines at spaces so that each line `fits`.
fn wrap(s: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in s.split_whitespace() {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if fits(&candidate) || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// A polyline thinned to vertices at least `min` pixels apart (`at` maps a point to its
/// pixel), the ends and every local extreme of y kept: a thick line through vertices a pixel
/// or two apart, each rounded to the pixel grid, is drawn jagged where the curve is smooth.
pub(crate) fn thin(points: Vec<(f64, f64)>, at: impl Fn(&(f64, f64)) -> (i32, i32), min: i32) -> Vec<(f64, f64)> {
    if points.len() < 3 {
        return points;
    }
    let extreme = |i: usize| {
        let (a, b, c) = (points[i - 1].1, points[i].1, points[i + 1].1);
        (b > a && b >= c) || (b < a && b <= c)
    };
    let mut kept = vec![points[0]];
    let mut last = at(&points[0]);
    for (i, p) in points.iter().enumerate().take(points.len() - 1).skip(1) {
        let here = at(p);
        let far = (here.0 - last.0).abs().max((here.1 - last.1).abs()) >= min;
        if far || extreme(i) {
            kept.push(*p);
            last = here;
        }
    }
    kept.push(points[points.len() - 1]);
    kept
}

/// The parts of a polyline inside lo ≤ y ≤ hi, each cut exactly at the bound it crosses.
/// A segment with both ends outside (or an end not finite) is dropped: that is where a curve
/// passes through infinity.
pub(crate) fn clip(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (lo..=hi).contains(&y);
    let cut = |a: (f64, f64), b: (f64, f64)| {
        let bound = if b.1 > hi { hi } else { lo };
        let s = (bound - a.1) / (b.1 - a.1);
        (a.0 + s * (b.0 - a.0), bound)
    };
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let finite = a.1.is_finite() && b.1.is_finite();
        match (inside(a.1), inside(b.1)) {
            (true, true) => {
                if run.is_empty() {
                    run.push(a);
                }
                run.push(b);
            }
            (true, false) if finite => {
                if run.is_empty() {
                    run.push(a);
                }
                run.push(cut(a, b));
                runs.push(std::mem::take(&mut run));
            }
            (false, true) if finite => run.extend([cut(b, a), b]),
            _ => {
                if run.len() > 1 {
                    runs.push(std::mem::take(&mut run));
                }
                run.clear();
            }
        }
    }
    if run.len() > 1 {
        runs.push(run);
    }
    if points.len() == 1 && inside(points[0].1) {
        runs.push(points.to_vec());
    }
    runs
}

/// A backend that draws nothing and records the box of every text, for the tests that no
/// two texts of a figure overlap.
#[cfg(test)]
pub(crate) mod record {
    use super::Figure;
    use plotters::backend::DrawingBackend;
    use plotters::prelude::IntoDrawingArea;
    use plotters::style::text_anchor::{HPos, VPos};
    use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};

    /// A text and its box (left, top, right, bottom) in pixels.
    pub(crate) type TextBox = (String, super::super::place::Rect);

    struct Recorder(std::rc::Rc<std::cell::RefCell<Vec<TextBox>>>);

    impl DrawingBackend for Recorder {
        type ErrorType = std::io::Error;

        fn get_size(&self) -> (u32, u32) {
            (1200, 800)
        }

        fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            Ok(())
        }

        fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            Ok(())
        }

        fn draw_pixel(&mut self, _: BackendCoord, _: BackendColor) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            Ok(())
        }

        fn draw_text<S: BackendTextStyle>(
            &mut self,
            text: &str,
            style: &S,
            pos: BackendCoord,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            if text.trim().is_empty() || style.color().alpha == 0.0 {
                return Ok(());
            }
            let ((x0, y0), (x1, y1)) = style.layout_box(text).map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
            let (w, h) = (x1 - x0, y1 - y0);
            let dx = match style.anchor().h_pos {
                HPos::Left => 0,
                HPos::Right => -w,
                HPos::Center => -w / 2,
            };
            let dy = match style.anchor().v_pos {
                VPos::Top => 0,
                VPos::Center => -h / 2,
                VPos::Bottom => -h,
            };
            let t = style.transform();
            let corners = [(0, 0), (w, 0), (0, h), (w, h)].map(|(x, y)| t.transform(x + dx, y + dy));
            let xs = corners.map(|c| c.0 + pos.0);
            let ys = corners.map(|c| c.1 + pos.1);
            let (l, r) = (*xs.iter().min().unwrap_or(&0), *xs.iter().max().unwrap_or(&0));
            let (top, b) = (*ys.iter().min().unwrap_or(&0), *ys.iter().max().unwrap_or(&0));
            self.0.borrow_mut().push((text.to_string(), (l, top, r, b)));
            Ok(())
        }
    }

    /// The text boxes of `fig` drawn at 1200×800.
    pub(crate) fn texts(fig: &impl Figure) -> Vec<TextBox> {
        super::super::font::register().unwrap();
        let boxes = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
        {
            let root = Recorder(boxes.clone()).into_drawing_area();
            fig.draw(&root).unwrap();
        }
        boxes.take()
    }

    /// The pixels of `fig` drawn at 1200×800 as the PNG is, in RGB rows from the top.
    pub(crate) fn pixels(fig: &impl Figure) -> Vec<u8> {
        super::super::font::register().unwrap();
        let (w, h) = super::SIZE;
        let mut buffer = vec![0u8; (w * h * 3) as usize];
        {
            let root = plotters::prelude::BitMapBackend::with_buffer(&mut buffer, super::SIZE).into_drawing_area();
            super::render(fig, &root).unwrap();
        }
        buffer
    }

    /// The colour of pixel (x, y) of `pixels`.
    pub(crate) fn at(pixels: &[u8], (x, y): (i32, i32)) -> [u8; 3] {
        let i = 3 * (y as usize * super::SIZE.0 as usize + x as usize);
        [pixels[i], pixels[i + 1], pixels[i + 2]]
    }

    /// The maps from value to pixel of a chart's x and y axes (linear), read off the tick
    /// labels of `fig`: x labels are centred below their tick, y labels centred beside theirs.
    /// `fig` must have a single linear chart whose tick labels are plain numbers.
    pub(crate) fn linear_axes(fig: &impl Figure) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
        linear_axes_where(fig, |_| true)
    }

    /// [`linear_axes`] from the number labels whose box `keep` accepts (a typographic minus
    /// read as one).
    pub(crate) fn linear_axes_where(
        fig: &impl Figure,
        keep: impl Fn(&super::super::place::Rect) -> bool,
    ) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
        let numbers: Vec<(f64, super::super::place::Rect)> = texts(fig)
            .into_iter()
            .filter(|(_, r)| keep(r))
            .filter_map(|(t, r)| t.replace('−', "-").parse::<f64>().ok().map(|v| (v, r)))
            .collect();
        let bottom = numbers.iter().map(|n| n.1.1).max().unwrap();
        let (xs, ys): (Vec<_>, Vec<_>) = numbers.into_iter().partition(|n| n.1.1 == bottom);
        let fit = |ticks: Vec<(f64, f64)>| {
            assert!(ticks.len() >= 2, "{ticks:?}");
            let (a, b) = (ticks[0], ticks[ticks.len() - 1]);
            move |v: f64| a.1 + (v - a.0) * (b.1 - a.1) / (b.0 - a.0)
        };
        let centre = |lo: i32, hi: i32| f64::from(lo + hi) / 2.0;
        (
            fit(xs.into_iter().map(|(v, r)| (v, centre(r.0, r.2))).collect()),
            fit(ys.into_iter().map(|(v, r)| (v, centre(r.1, r.3))).collect()),
        )
    }

    /// The pairs of texts of `fig` whose boxes intersect or touch (less than 2 pixels apart
    /// both ways: two texts that touch read as one).
    pub(crate) fn overlapping(fig: &impl Figure) -> Vec<(TextBox, TextBox)> {
        let boxes = texts(fig);
        let mut out = Vec::new();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                let (p, q) = (a.1, b.1);
                if p.0 < q.2 + 2 && q.0 < p.2 + 2 && p.1 < q.3 + 2 && q.1 < p.3 + 2 {
                    out.push((a.clone(), b.clone()));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn clipping_cuts_at_the_bound_and_drops_passages_through_infinity() {
        let runs = clip(&[(0.0, 0.0), (1.0, 2.0), (2.0, 100.0), (3.0, -100.0), (4.0, -2.0), (5.0, 0.0)], -4.0, 4.0);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_relative_eq!(runs[0].last().unwrap().1, 4.0);
        assert_relative_eq!(runs[0].last().unwrap().0, 1.0 + 2.0 / 98.0, epsilon = 1e-12);
        assert_relative_eq!(runs[1][0].1, -4.0);
        assert_eq!(runs[1].len(), 3);
        assert!(clip(&[(0.0, f64::INFINITY), (1.0, 1.0)], -4.0, 4.0).is_empty());
    }

    /// A subtitle of three lines is drawn whole (it was cut after two, "coherence ="), and
    /// a longer one says where it is cut.
    #[test]
    fn subtitles_are_not_cut_silently() {
        let lines: Vec<String> = (0..3).map(|k| format!("line {k}")).collect();
        assert_eq!(shown(lines.clone()), lines);
        let many: Vec<String> = (0..6).map(|k| format!("line {k}")).collect();
        let cut = shown(many);
        assert_eq!(cut.len(), SUBTITLE_LINES);
        assert!(cut.last().unwrap().ends_with('…'));
        let words = wrap("a study of the full car. Road: class C, coherence = 0.5", |s| s.len() <= 20);
        assert_eq!(words.join(" "), "a study of the full car. Road: class C, coherence = 0.5");
    }

    /// The bounds' colour is far from every curve's.
    #[test]
    fn bounds_and_curves_have_distinct_colours() {
        let d = |a: RGBColor, b: RGBColor| {
            let c = |x: u8, y: u8| (f64::from(x) - f64::from(y)).powi(2);
            (c(a.0, b.0) + c(a.1, b.1) + c(a.2, b.2)).sqrt()
        };
        for c in PALETTE {
            assert!(d(c, BOUND) > 120.0, "{c:?}");
        }
    }

    /// Thinning keeps the ends and the peak and leaves no two vertices closer than asked
    /// but at an extreme.
    #[test]
    fn thinning_keeps_ends_and_extremes() {
        let points: Vec<(f64, f64)> = (0..=600).map(|i| (f64::from(i), -(f64::from(i) - 301.0).powi(2))).collect();
        let px = |p: &(f64, f64)| ((p.0 * 1.5) as i32, 0);
        let thinned = thin(points.clone(), px, 4);
        assert_eq!(thinned.first(), points.first());
        assert_eq!(thinned.last(), points.last());
        assert!(thinned.contains(&(301.0, 0.0)), "the peak");
        // 900 px at 4 px a vertex
        assert!(thinned.len() < 240 && thinned.len() > 200, "{}", thinned.len());
        let close = thinned.windows(2).filter(|w| px(&w[1]).0 - px(&w[0]).0 < 4).count();
        assert!(close <= 2, "{close} pairs closer than 4 px");
    }

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        let rising = (0..100).map(|i| (f64::from(i) / 99.0, f64::from(i) / 99.0));
        assert!(matches!(quiet_corner(rising), SeriesLabelPosition::UpperLeft));
        let low_right = [(0.9, 0.1), (0.8, 0.2)].into_iter().chain((0..10).map(|i| (0.2, 0.1 * f64::from(i))));
        assert!(matches!(quiet_corner(low_right), SeriesLabelPosition::UpperRight));
        assert!(matches!(quiet_corner(std::iter::empty()), SeriesLabelPosition::UpperRight));
    }

    /// Draws a little, then fails.
    struct Failing;

    impl Figure for Failing {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
        where
            DB::ErrorType: 'static,
        {
            root.draw(&Rectangle::new([(10, 10), (200, 100)], RED.filled()))?;
            Err("the drawing failed half way".into())
        }
    }

    #[test]
    fn a_drawing_that_fails_leaves_no_file() {
        let root = tempfile::tempdir().unwrap();
        let dir = crate::sink::OutputDir::existing(root.path());
        let folder = Folder::of(&dir).unwrap();
        let e = save(&Failing, &folder, "fig").unwrap_err().to_string();
        assert!(e.contains("fig.png") && e.contains("failed half way"), "{e}");
        for sub in [dir.plots(), dir.private().join("tmp")] {
            assert_eq!(std::fs::read_dir(&sub).unwrap().count(), 0, "{} is not empty", sub.display());
        }
    }

    #[test]
    fn wrapping_keeps_words_whole() {
        let lines = wrap("one two three four", |s| s.len() <= 9);
        assert_eq!(lines, vec!["one two", "three", "four"]);
    }
}
