//! The progress bar of `docam scan` and `docam calibrate` over their inputs: one line on stderr,
//! redrawn in place, only when stderr is a terminal and there is more than one input.

use std::io::IsTerminal;

/// Width of the bar in characters.
const BAR: usize = 24;

/// A progress bar `[████████░░░░░░░░] 3/10 left02.jpg`.
pub struct Progress {
    total: usize,
    active: bool,
}

impl Progress {
    /// A bar over `total` images (inactive unless stderr is a terminal and `total` > 1).
    pub fn new(total: usize) -> Self {
        Self {
            total,
            active: total > 1 && std::io::stderr().is_terminal(),
        }
    }

    /// Shows that image `index` (from 0) of the total, `name`, is being processed.
    pub fn show(&self, index: usize, name: &str) {
        if self.active {
            eprint!("\r\x1b[2K{}", line(index, self.total, name));
        }
    }

    /// Erases the bar (before other output, and at the end).
    pub fn clear(&self) {
        if self.active {
            eprint!("\r\x1b[2K");
        }
    }
}

/// The bar's text with `index` images done out of `total`.
fn line(index: usize, total: usize, name: &str) -> String {
    let filled = (index * BAR).checked_div(total).unwrap_or(0).min(BAR);
    format!(
        "[{}{}] {}/{total} {name}",
        "█".repeat(filled),
        "░".repeat(BAR - filled),
        index + 1
    )
}

#[cfg(test)]
mod tests {
    use super::line;

    #[test]
    fn the_bar_fills_with_the_images_done() {
        assert_eq!(
            line(0, 4, "a.jpg"),
            format!("[{}] 1/4 a.jpg", "░".repeat(24))
        );
        assert_eq!(
            line(2, 4, "c.jpg"),
            format!("[{}{}] 3/4 c.jpg", "█".repeat(12), "░".repeat(12))
        );
    }
}
