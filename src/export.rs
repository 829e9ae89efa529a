//! Report figures: a [`crate::plot::Figure`] drawn by plotters to PNG or SVG.
//!
//! No system fonts: the shipped DejaVu Sans (`assets/fonts/`, Bitstream Vera licence beside
//! it) is compiled in and registered with plotters' ab_glyph text support as "sans-serif", so
//! the export runs on a headless machine without fontconfig, X or network. PNGs carry the DPI
//! in their pHYs chunk; text sizes are given in points and scaled with the DPI.

mod render;

pub use render::{Layout, PixelRect};

use crate::plot::Figure;

/// The font every figure uses (DejaVu Sans 2.37, from Debian's fonts-dejavu-core).
pub static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Why a figure could not be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExportError {
    /// Bad size or DPI.
    #[error("{0}")]
    Invalid(String),
    /// The shipped font could not be registered.
    #[error("font: {0}")]
    Font(String),
    /// plotters failed while drawing.
    #[error("drawing: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding: {0}")]
    Encode(String),
    /// The file could not be written (the operating system's kind and text: `std::io::Error`
    /// is neither `Clone` nor `Eq`).
    #[error("{}: cannot write: {message}", path.display())]
    Write { path: std::path::PathBuf, kind: std::io::ErrorKind, message: String },
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    #[default]
    Png,
    Svg,
}

impl Format {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// Size and resolution of a figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Dots per inch: scales text (given in points) and line widths; written to PNG pHYs.
    pub dpi: f64,
}

impl Default for RenderOptions {
    /// 1600 × 1000 px at 150 dpi (10.7 × 6.7 in).
    fn default() -> Self {
        Self { width: 1600, height: 1000, dpi: 150.0 }
    }
}

impl RenderOptions {
    fn check(&self) -> Result<(), ExportError> {
        if !(200..=20_000).contains(&self.width) || !(150..=20_000).contains(&self.height) {
            return Err(ExportError::Invalid(format!(
                "figure size {}×{} px: width must be 200…20000 and height 150…20000",
                self.width, self.height
            )));
        }
        if !(self.dpi.is_finite() && (30.0..=1200.0).contains(&self.dpi)) {
            return Err(ExportError::Invalid(format!("DPI {} must lie in 30…1200", self.dpi)));
        }
        Ok(())
    }
}

/// Parses "WxH" (e.g. "1600x1000").
pub fn parse_size(s: &str) -> Result<(u32, u32), ExportError> {
    let bad =
        || ExportError::Invalid(format!("size \"{s}\": expected WIDTHxHEIGHT in pixels, e.g. 1600x1000"));
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    Ok((w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?))
}

/// Registers the shipped font with plotters (once per process).
pub fn register_font() -> Result<(), ExportError> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT)
            .map_err(|_| "the shipped DejaVuSans.ttf is not a valid font".to_string())
    })
    .clone()
    .map_err(ExportError::Font)
}

/// A rendered PNG and where its panels were drawn.
#[derive(Debug, Clone)]
pub struct Png {
    pub bytes: Vec<u8>,
    pub layout: Layout,
}

/// Draws `figure` as a PNG.
pub fn render_png(figure: &Figure, opts: &RenderOptions) -> Result<Png, ExportError> {
    opts.check()?;
    register_font()?;
    let (w, h) = (opts.width, opts.height);
    let mut rgb = vec![255u8; (w as usize) * (h as usize) * 3];
    let layout = {
        let backend = plotters::backend::BitMapBackend::with_buffer(&mut rgb, (w, h));
        render::draw(backend, figure, opts)?
    };
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let ppm = (opts.dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit: png::Unit::Meter }));
        let mut writer = enc.write_header().map_err(|e| ExportError::Encode(e.to_string()))?;
        writer.write_image_data(&rgb).map_err(|e| ExportError::Encode(e.to_string()))?;
        writer.finish().map_err(|e| ExportError::Encode(e.to_string()))?;
    }
    Ok(Png { bytes, layout })
}

/// Draws `figure` as SVG text (text as `<text>` elements in "sans-serif"; the layout was
/// measured with the shipped font).
pub fn render_svg(figure: &Figure, opts: &RenderOptions) -> Result<(String, Layout), ExportError> {
    opts.check()?;
    register_font()?;
    let mut s = String::new();
    let layout = {
        let backend = plotters::backend::SVGBackend::with_string(&mut s, (opts.width, opts.height));
        render::draw(backend, figure, opts)?
    };
    Ok((s, layout))
}

/// Renders `figure` and writes it to `path` in `format`.
pub fn write(
    figure: &Figure,
    opts: &RenderOptions,
    format: Format,
    path: &std::path::Path,
) -> Result<(), ExportError> {
    let bytes = match format {
        Format::Png => render_png(figure, opts)?.bytes,
        Format::Svg => render_svg(figure, opts)?.0.into_bytes(),
    };
    std::fs::write(path, bytes).map_err(|e| ExportError::Write {
        path: path.to_path_buf(),
        kind: e.kind(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_are_checked() {
        assert_eq!(parse_size("1600x1000").expect("valid"), (1600, 1000));
        assert_eq!(parse_size("800×600").expect("valid"), (800, 600));
        assert!(parse_size("1600").is_err());
        assert!(parse_size("ax3").is_err());
        let o = RenderOptions { width: 10, ..RenderOptions::default() };
        assert!(o.check().expect_err("too small").to_string().contains("10×1000"));
        let o = RenderOptions { dpi: 0.0, ..RenderOptions::default() };
        assert!(o.check().is_err());
    }

    #[test]
    fn shipped_font_registers() {
        register_font().expect("the shipped font parses");
        register_font().expect("twice is fine");
    }
}
