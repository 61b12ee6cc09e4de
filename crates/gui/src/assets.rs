//! The page, embedded in the binary at build time: the server needs no
//! files next to it, and the page needs no network (no CDN, no build step).

/// `web/index.html`.
pub const INDEX_HTML: &str = include_str!("../web/index.html");
/// `web/app.js`.
pub const APP_JS: &str = include_str!("../web/app.js");
/// `web/style.css`.
pub const STYLE_CSS: &str = include_str!("../web/style.css");
/// `web/favicon.svg`.
pub const FAVICON_SVG: &str = include_str!("../web/favicon.svg");

/// A file by its name under `/`, with its content type.
pub fn get(name: &str) -> Option<(&'static str, &'static str)> {
    match name {
        "index.html" => Some((INDEX_HTML, "text/html; charset=utf-8")),
        "app.js" => Some((APP_JS, "text/javascript; charset=utf-8")),
        "style.css" => Some((STYLE_CSS, "text/css; charset=utf-8")),
        "favicon.svg" => Some((FAVICON_SVG, "image/svg+xml")),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_page_references_only_embedded_files() {
        // No CDN: every src/href in the page is one of ours.
        for attr in ["src=\"", "href=\""] {
            for part in super::INDEX_HTML.split(attr).skip(1) {
                let target = part.split('"').next().unwrap();
                assert!(
                    super::get(target.trim_start_matches('/')).is_some(),
                    "index.html refers to {target}, which is not embedded"
                );
            }
        }
        assert!(!super::APP_JS.contains("http://") && !super::APP_JS.contains("https://"));
    }
}
