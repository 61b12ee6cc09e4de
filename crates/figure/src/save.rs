//! Saving figures: every figure is built as SVG text, then written as SVG or
//! rendered to PNG, chosen by the file extension.
//!
//! PNGs are rendered with resvg and an embedded DejaVu Sans font, so they
//! look the same on every machine and need no system fonts. Figures should
//! use `font-family="DejaVu Sans"` (or leave it unset).

use anyhow::{bail, Context};
use std::path::{Path, PathBuf};

/// `text` made safe inside SVG text and attribute values.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Write `svg` to `path`: as-is for `.svg`, rendered for `.png`.
pub fn save(svg: &str, path: &Path) -> anyhow::Result<()> {
    let bytes = match extension(path).as_deref() {
        Some("svg") => svg.as_bytes().to_vec(),
        Some("png") => render_png(svg)?,
        _ => bail!(
            "cannot tell the figure format of {}: use a .svg or .png file name",
            path.display()
        ),
    };
    write_file(path, &bytes)
}

/// Write `svg` both as `<stem>.svg` and `<stem>.png` beside each other and
/// return the two paths written.
pub fn save_svg_and_png(svg: &str, stem: &Path) -> anyhow::Result<[PathBuf; 2]> {
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let png = render_png(svg)?;
    write_file(&svg_path, svg.as_bytes())?;
    write_file(&png_path, &png)?;
    Ok([svg_path, png_path])
}

/// Check that a path names a figure format we can write, before any work.
pub fn check_extension(path: &Path) -> anyhow::Result<()> {
    match extension(path).as_deref() {
        Some("svg") | Some("png") => Ok(()),
        _ => bail!(
            "cannot tell the figure format of {}: use a .svg or .png file name",
            path.display()
        ),
    }
}

/// Check, before any work, that a figure can be written at `path` (given
/// with option `flag`): a `.svg` or `.png` name, not a folder, in a folder
/// that is or can be made.
pub fn check_figure(path: &Path, flag: &str) -> anyhow::Result<()> {
    check_extension(path)?;
    crate::files::check_out_file(path, flag)
}

/// Render SVG text to PNG bytes at its natural size.
pub fn render_png(svg: &str) -> anyhow::Result<Vec<u8>> {
    render(svg)?.encode_png().context("could not encode PNG")
}

/// Render SVG text to pixels at its natural size: width, height and RGBA
/// bytes, row by row (for animations).
pub fn render_rgba(svg: &str) -> anyhow::Result<(u32, u32, Vec<u8>)> {
    let pixmap = render(svg)?;
    Ok((pixmap.width(), pixmap.height(), pixmap.take()))
}

fn render(svg: &str) -> anyhow::Result<resvg::tiny_skia::Pixmap> {
    let mut options = resvg::usvg::Options {
        font_family: "DejaVu Sans".to_string(),
        ..Default::default()
    };
    options
        .fontdb_mut()
        .load_font_data(dejavu::sans::regular().to_vec());
    let tree = resvg::usvg::Tree::from_str(svg, &options).context("figure is not valid SVG")?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .context("figure has zero size")?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
}

fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    crate::files::check_out_file(path, "cannot write")?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create folder {}", dir.display()))?;
    }
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_text_and_shapes_to_png() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
            <rect x="0" y="0" width="10" height="10" fill="black"/>
            <text x="12" y="15" font-size="12">A</text></svg>"#;
        let png = render_png(svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn rejects_unknown_extension() {
        assert!(check_extension(Path::new("x.jpg")).is_err());
        assert!(check_extension(Path::new("x.PNG")).is_ok());
    }
}
