//! The bundled font, registered with plotters before the first figure is drawn.
//!
//! plotters' default `ttf` feature looks fonts up through fontconfig, which a bare machine
//! does not have; with `ab_glyph` it draws with the font we give it. DejaVu Sans (licence in
//! `assets/fonts/LICENSE-DejaVu.txt`) covers the Greek letters and symbols the labels use.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The family name the figures ask for; SVG viewers substitute their own sans-serif font.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font under `FAMILY` ("sans-serif"); runs once, later calls return the first result.
pub fn register() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow::anyhow!(
            "the bundled font DejaVu Sans could not be loaded"
        ))
    }
}
