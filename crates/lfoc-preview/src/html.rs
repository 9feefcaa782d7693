//! The page: `page/index.html` with its `{{slots}}` filled by the title, the page's style and
//! script, the vendored libraries and the document. Everything is inline, so the file opens
//! from disk with no network and no other file.

/// The page's skeleton, style and script (`page/`).
const TEMPLATE: &str = include_str!("page/index.html");
const STYLE: &str = include_str!("page/style.css");
const APP: &str = include_str!("page/app.js");
/// Vendored libraries, with their licences beside them (`vendor/README.md`).
const THREE: &str = include_str!("vendor/three.min.js");
const UPLOT: &str = include_str!("vendor/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("vendor/uPlot.min.css");

/// The HTML page for `document` (an `lfoc.preview/1` JSON text).
pub fn page(title: &str, document: &str) -> String {
    let title = escape_html(title);
    // In a script element only `</script` (and `<!--`) end or confuse the element; a JSON text
    // has `<` only inside strings, where `\u003c` means the same.
    let document = document.replace('<', "\\u003c");
    let slot = |name: &str| -> &str {
        match name {
            "title" => &title,
            "style" => STYLE,
            "uplot_css" => UPLOT_CSS,
            "document" => &document,
            "three" => THREE,
            "uplot" => UPLOT,
            "app" => APP,
            _ => "",
        }
    };
    // One pass over the template: what a slot inserts is never searched for slots again.
    let mut out = String::with_capacity(TEMPLATE.len() + document.len() + THREE.len() + 100_000);
    let mut rest = TEMPLATE;
    while let Some(open) = rest.find("{{") {
        let Some(close) = rest[open..].find("}}") else {
            break;
        };
        out.push_str(&rest[..open]);
        out.push_str(slot(&rest[open + 2..open + close]));
        rest = &rest[open + close + 2..];
    }
    out.push_str(rest);
    out
}

fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inline scripts end at the first `</script`: none of the embedded texts may contain one.
    #[test]
    fn no_embedded_text_closes_its_element() {
        for (name, text) in [("app", APP), ("three", THREE), ("uplot", UPLOT)] {
            let lower = text.to_ascii_lowercase();
            assert!(!lower.contains("</script"), "{name} contains </script");
            assert!(!lower.contains("<!--"), "{name} contains <!--");
        }
        for (name, text) in [("style", STYLE), ("uplot_css", UPLOT_CSS)] {
            assert!(
                !text.to_ascii_lowercase().contains("</style"),
                "{name} contains </style"
            );
        }
    }

    #[test]
    fn every_slot_is_filled_once_and_the_document_cannot_close_its_script() {
        let page = page("a <b> & \"c\"", r#"{"text":"</script><!--"}"#);
        assert!(!page.contains("{{"), "an unfilled slot");
        assert!(page.contains("<title>a &lt;b&gt; &amp; &quot;c&quot;</title>"));
        assert!(page.contains(r#"{"text":"\u003c/script>\u003c!--"}"#));
        assert_eq!(page.matches("<script").count(), 4);
    }
}
