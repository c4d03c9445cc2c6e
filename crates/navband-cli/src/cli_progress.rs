//! Progress bars on a terminal (indicatif), hidden when stderr is piped.

use std::io::IsTerminal;

/// A bar of `len` steps drawn with `template` on stderr when it is a terminal, else hidden.
pub fn bar(len: u64, template: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(len);
    b.set_style(
        indicatif::ProgressStyle::with_template(template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b
}
