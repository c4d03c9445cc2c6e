//! `navband-out/index.html`: one page linking every scenario's figures, replay and metrics.

/// One linked item: its title, a line of figures, and (label, relative link) pairs.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Title.
    pub title: String,
    /// One line of figures.
    pub summary: String,
    /// Links: (label, relative path).
    pub links: Vec<(String, String)>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The index page of `sections`: (section title, entries).
pub fn index_html(title: &str, sections: &[(String, Vec<Entry>)]) -> String {
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>body{{font:15px system-ui,sans-serif;margin:24px;max-width:1000px;color:#222}}li{{margin:6px 0}}a{{margin-right:10px}}.s{{color:#555}}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    for (name, entries) in sections {
        s += &format!("<h2>{}</h2>\n<ul>\n", esc(name));
        for e in entries {
            s += &format!(
                "<li><b>{}</b> <span class=\"s\">{}</span><br>",
                esc(&e.title),
                esc(&e.summary)
            );
            for (label, href) in &e.links {
                s += &format!("<a href=\"{}\">{}</a>", esc(href), esc(label));
            }
            s += "</li>\n";
        }
        s += "</ul>\n";
    }
    s + "</body></html>\n"
}
