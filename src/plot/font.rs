//! The one font of every plot, embedded in the binary so that text renders on any machine:
//! DejaVu Sans (Bitstream Vera license, `assets/fonts/LICENSE`), registered with plotters'
//! ab_glyph backend under the generic family names. The SVG files name the family
//! (`sans-serif`), which every viewer resolves.

use super::PlotError;
use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// DejaVu Sans 2.37.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The family every text style of the plots names.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the embedded font (once per process) for the families plotters may ask for.
pub(crate) fn register() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        ["sans-serif", "serif", "monospace"].iter().all(|family| {
            [FontStyle::Normal, FontStyle::Bold]
                .into_iter()
                .all(|style| register_font(family, style, DEJAVU_SANS).is_ok())
        })
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::{FontDesc, FontFamily};

    #[test]
    fn the_embedded_font_measures_text() {
        register().unwrap();
        let font = FontDesc::new(FontFamily::SansSerif, 20.0, FontStyle::Normal);
        let (w, h) = font.box_size("rms_body_acc_wk [m/s²]").unwrap();
        assert!(w > 150 && h > 10, "{w} x {h}");
    }
}
