//! What gets printed on a generated page: a heading, paragraphs of running text, sometimes a logo
//! block, a rule and a table (documents); a shop's items and total (receipts); a band, a chip, a
//! name and a number (cards). The words come from a small vocabulary written for this crate.

use crate::color::Rgb8;
use crate::font::{ADVANCE, GLYPH_ROWS};
use crate::page::{Block, BlockRole, Mark, Page, PageKind, TextLine, TextRole};
use crate::random::Draw;

const WORDS: &[&str] = &[
    "the", "of", "and", "to", "in", "for", "on", "with", "by", "at", "from", "as", "is", "are",
    "was", "be", "this", "that", "each", "all", "any", "our", "your", "their", "will", "may",
    "must", "shall", "can", "not", "page", "paper", "camera", "photo", "corner", "plane", "light",
    "shadow", "edge", "line", "point", "image", "scan", "copy", "file", "record", "report",
    "table", "value", "total", "number", "date", "time", "order", "invoice", "account", "payment",
    "balance", "amount", "service", "customer", "office", "project", "meeting", "review", "notice",
    "letter", "contract", "section", "clause", "term", "period", "annual", "monthly", "weekly",
    "first", "second", "third", "final", "new", "old", "small", "large", "short", "long", "clear",
    "simple", "known", "exact", "true", "right", "left", "upper", "lower", "inner", "outer",
    "north", "south", "river", "market", "street", "garden", "window", "door", "house", "school",
    "library", "museum", "station", "harbour", "bridge", "valley", "forest", "winter", "summer",
    "spring", "autumn", "morning", "evening", "travel", "result", "method", "measure", "sample",
    "signal", "noise", "focus", "angle", "distance", "height", "width", "ratio", "scale", "model",
    "system", "design", "draft", "version", "update", "change", "request", "approve", "deliver",
    "receive", "return", "include", "provide", "follow", "consider", "prepare", "complete",
];

const HEADINGS: &[&str] = &[
    "Annual Report",
    "Invoice",
    "Meeting Notes",
    "Project Plan",
    "Service Agreement",
    "Delivery Note",
    "Quarterly Review",
    "Notice of Change",
    "Field Survey",
    "Lab Record",
    "Purchase Order",
    "Statement",
    "Minutes",
    "Travel Expenses",
    "Course Outline",
];

const SHOPS: &[&str] = &[
    "CORNER MARKET",
    "RIVER CAFE",
    "NORTH BAKERY",
    "GARDEN SUPPLY",
    "STATION KIOSK",
    "HARBOUR FISH",
    "VALLEY BOOKS",
    "MUSEUM SHOP",
];

const ITEMS: &[&str] = &[
    "COFFEE",
    "BREAD",
    "MILK 1L",
    "APPLES",
    "TEA BOX",
    "NOTEBOOK",
    "PEN SET",
    "BATTERY",
    "SOAP",
    "RICE 2KG",
    "OLIVE OIL",
    "CHEESE",
    "TOMATOES",
    "ENVELOPES",
    "STAMPS",
    "WATER",
];

const NAMES: &[&str] = &[
    "ANA MORENO",
    "LUIS ORTEGA",
    "MEI TANAKA",
    "OMAR HADDAD",
    "EVA NOVAK",
    "RAVI MEHTA",
    "SARA LINDQVIST",
    "JONAS WEBER",
];

/// Inks: near-black, dark grey, dark blue (sRGB).
const INKS: &[Rgb8] = &[
    Rgb8([18, 18, 20]),
    Rgb8([35, 35, 38]),
    Rgb8([52, 52, 56]),
    Rgb8([22, 32, 70]),
];

/// Logo and band colours (sRGB).
const BRANDS: &[Rgb8] = &[
    Rgb8([180, 30, 40]),
    Rgb8([20, 90, 170]),
    Rgb8([20, 130, 80]),
    Rgb8([200, 120, 20]),
    Rgb8([90, 40, 140]),
];

/// The page of `kind` with content drawn from `draw`.
pub(crate) fn page(kind: PageKind, draw: &mut Draw) -> Page {
    match kind {
        PageKind::Receipt { .. } => receipt(kind, draw),
        PageKind::Card => card(draw),
        PageKind::A4 | PageKind::Letter | PageKind::Legal | PageKind::A5 => document(kind, draw),
    }
}

fn pick<T: Copy>(draw: &mut Draw, items: &[T], fallback: T) -> T {
    draw.pick(items).copied().unwrap_or(fallback)
}

fn word(draw: &mut Draw) -> &'static str {
    pick(draw, WORDS, "the")
}

/// The number of characters that fit in `width_mm` with cells of `cell_mm`.
fn chars_in(width_mm: f64, cell_mm: f64) -> usize {
    (((width_mm / cell_mm) + 1.0) / ADVANCE as f64)
        .floor()
        .max(0.0) as usize
}

/// Width of `n` characters (mm).
fn width_of(n: usize, cell_mm: f64) -> f64 {
    (n * ADVANCE).saturating_sub(1) as f64 * cell_mm
}

fn capitalize(w: &str) -> String {
    let mut c = w.chars();
    match c.next() {
        Some(first) => first.to_ascii_uppercase().to_string() + c.as_str(),
        None => String::new(),
    }
}

/// A paragraph's lines of at most `max_chars` characters, `n_lines` long (the last one shorter).
fn paragraph(draw: &mut Draw, max_chars: usize, n_lines: usize) -> Vec<String> {
    let mut lines = Vec::with_capacity(n_lines);
    let mut sentence_start = true;
    for i in 0..n_lines {
        let last = i + 1 == n_lines;
        let target = if last {
            draw.int(max_chars / 4, (max_chars * 3) / 4)
        } else {
            max_chars
        };
        let mut line = String::new();
        loop {
            let base = word(draw);
            let mut w = if sentence_start {
                capitalize(base)
            } else {
                base.to_string()
            };
            if draw.chance(0.04) {
                w = format!("{}", draw.int(2, 9999));
            }
            let end = if draw.chance(0.1) {
                "."
            } else if draw.chance(0.06) {
                ","
            } else {
                ""
            };
            let piece_len = w.len() + end.len() + usize::from(!line.is_empty());
            if line.len() + piece_len > target {
                break;
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(&w);
            line.push_str(end);
            sentence_start = end == ".";
        }
        if last {
            if line.ends_with(',') {
                line.pop();
            }
            if !line.ends_with('.') {
                line.push('.');
            }
            sentence_start = true;
        }
        lines.push(line);
    }
    lines
}

fn text(text: String, x_mm: f64, y_mm: f64, cell_mm: f64, color: Rgb8, role: TextRole) -> Mark {
    Mark::Text(TextLine {
        text,
        x_mm,
        y_mm,
        cell_mm,
        color,
        role,
    })
}

fn block(
    x_mm: f64,
    y_mm: f64,
    width_mm: f64,
    height_mm: f64,
    color: Rgb8,
    role: BlockRole,
) -> Mark {
    Mark::Block(Block {
        x_mm,
        y_mm,
        width_mm,
        height_mm,
        color,
        role,
    })
}

fn paper(draw: &mut Draw) -> Rgb8 {
    let base = draw.uniform(236.0, 252.0);
    let warm = draw.uniform(-4.0, 4.0);
    Rgb8([
        (base + warm).clamp(0.0, 255.0) as u8,
        base as u8,
        (base - warm).clamp(0.0, 255.0) as u8,
    ])
}

/// A letter-like page: heading, optional logo and rule, paragraphs, optional table, footer.
fn document(kind: PageKind, draw: &mut Draw) -> Page {
    let (w, h) = kind.size_mm();
    let small = matches!(kind, PageKind::A5);
    let margin = if small {
        draw.uniform(10.0, 16.0)
    } else {
        draw.uniform(15.0, 25.0)
    };
    let cell = draw.uniform(0.30, 0.42);
    let ink = pick(draw, INKS, Rgb8([0, 0, 0]));
    let pitch = cell * draw.uniform(10.5, 12.5);
    let text_w = w - 2.0 * margin;
    let bottom = h - margin;
    let mut marks = Vec::new();
    let mut y = margin;

    // The logo block sits in the top-right corner; the heading keeps clear of it and the body
    // starts below it.
    let mut logo_bottom = y;
    let mut head_room = text_w;
    if draw.chance(0.5) {
        let side = draw.uniform(12.0, 22.0);
        let color = pick(draw, BRANDS, Rgb8([0, 0, 0]));
        marks.push(block(
            w - margin - side,
            y,
            side,
            side,
            color,
            BlockRole::Logo,
        ));
        logo_bottom = y + side;
        head_room = text_w - side - 4.0;
    }
    let mut head_cell = cell * draw.uniform(1.8, 2.6);
    let mut heading = pick(draw, HEADINGS, "Report").to_string();
    if draw.chance(0.5) {
        heading = heading.to_uppercase();
    }
    let head_len = heading.len();
    head_cell = head_cell.min(head_room / (head_len * ADVANCE) as f64);
    let head_color = if draw.chance(0.3) {
        Rgb8([25, 45, 110])
    } else {
        ink
    };
    marks.push(text(
        heading,
        margin,
        y,
        head_cell,
        head_color,
        TextRole::Heading,
    ));
    y += GLYPH_ROWS as f64 * head_cell + 2.0 * cell;
    let date = format!(
        "{:04}-{:02}-{:02}  Ref. {}",
        draw.int(2019, 2027),
        draw.int(1, 12),
        draw.int(1, 28),
        draw.int(1000, 99999)
    );
    marks.push(text(date, margin, y, cell, ink, TextRole::Body));
    y += pitch;
    y = y.max(logo_bottom + pitch);
    if draw.chance(0.6) {
        let thick = draw.uniform(0.3, 0.7);
        marks.push(block(margin, y, text_w, thick, ink, BlockRole::Rule));
        y += thick;
    }
    y += pitch;

    let max_chars = chars_in(text_w, cell);
    let table = draw.chance(0.4);
    let table_rows = if table { draw.int(3, 6) } else { 0 };
    let footer = draw.chance(0.6);
    let reserved = if table {
        (table_rows + 2) as f64 * pitch * 1.3 + pitch
    } else {
        0.0
    } + if footer { 2.0 * pitch } else { 0.0 };
    let body_bottom = bottom - reserved;
    while y + pitch <= body_bottom {
        let room = ((body_bottom - y) / pitch).floor() as usize;
        let n_lines = draw.int(2, 8).min(room);
        for line in paragraph(draw, max_chars, n_lines) {
            marks.push(text(line, margin, y, cell, ink, TextRole::Body));
            y += pitch;
        }
        y += pitch;
    }

    if table {
        let row_h = pitch * 1.3;
        let cols = ["Item", "Qty", "Price", "Amount"];
        let col_w = text_w / cols.len() as f64;
        let rule = |y: f64| block(margin, y, text_w, 0.3, ink, BlockRole::Rule);
        marks.push(rule(y));
        y += 0.3 * row_h;
        for (i, c) in cols.iter().enumerate() {
            marks.push(text(
                c.to_string(),
                margin + i as f64 * col_w,
                y,
                cell,
                ink,
                TextRole::Table,
            ));
        }
        y += 0.7 * row_h;
        marks.push(rule(y));
        y += 0.3 * row_h;
        for _ in 0..table_rows {
            let qty = draw.int(1, 12);
            let price = draw.int(100, 99999) as f64 / 100.0;
            let cells = [
                capitalize(word(draw)),
                qty.to_string(),
                format!("{price:.2}"),
                format!("{:.2}", price * qty as f64),
            ];
            for (i, c) in cells.into_iter().enumerate() {
                let limit = chars_in(col_w - cell, cell);
                let c: String = c.chars().take(limit).collect();
                marks.push(text(
                    c,
                    margin + i as f64 * col_w,
                    y,
                    cell,
                    ink,
                    TextRole::Table,
                ));
            }
            y += row_h;
        }
        marks.push(rule(y - 0.3 * row_h));
    }
    if footer {
        let f = format!("Page {} of {}", draw.int(1, 3), draw.int(3, 9));
        let fx = (w - width_of(f.len(), cell)) / 2.0;
        marks.push(text(
            f,
            fx,
            bottom - GLYPH_ROWS as f64 * cell,
            cell,
            ink,
            TextRole::Footer,
        ));
    }
    Page {
        kind,
        paper: paper(draw),
        marks,
    }
}

/// A till receipt: centred shop name, address and date, items with prices, total.
fn receipt(kind: PageKind, draw: &mut Draw) -> Page {
    let (w, h) = kind.size_mm();
    let margin = draw.uniform(3.5, 6.0);
    let cell = draw.uniform(0.26, 0.34);
    let pitch = cell * draw.uniform(10.5, 12.0);
    let ink = Rgb8([40, 40, 46]);
    let n = chars_in(w - 2.0 * margin, cell);
    let centred = |s: &str, cell: f64| (w - width_of(s.chars().count(), cell)) / 2.0;
    let mut marks = Vec::new();
    let mut y = margin + draw.uniform(2.0, 8.0);

    let head_cell = cell * 2.0;
    let shop = pick(draw, SHOPS, "SHOP").to_string();
    let shop: String = shop
        .chars()
        .take(chars_in(w - 2.0 * margin, head_cell))
        .collect();
    marks.push(text(
        shop.clone(),
        centred(&shop, head_cell),
        y,
        head_cell,
        ink,
        TextRole::Heading,
    ));
    y += GLYPH_ROWS as f64 * head_cell + pitch * 0.5;
    let street = format!(
        "{} {} STREET",
        draw.int(1, 240),
        capitalize(word(draw)).to_uppercase()
    );
    let date = format!(
        "{:02}/{:02}/{:04} {:02}:{:02}",
        draw.int(1, 28),
        draw.int(1, 12),
        draw.int(2019, 2027),
        draw.int(7, 21),
        draw.int(0, 59)
    );
    for line in [street, date] {
        let line: String = line.chars().take(n).collect();
        marks.push(text(
            line.clone(),
            centred(&line, cell),
            y,
            cell,
            ink,
            TextRole::Body,
        ));
        y += pitch;
    }
    let dashes = "-".repeat(n);
    marks.push(text(dashes.clone(), margin, y, cell, ink, TextRole::Body));
    y += pitch;

    // Items fill the paper down to room for the total block (four lines and the margin).
    let tail = 5.0 * pitch + margin;
    let mut total = 0.0;
    while y + pitch <= h - tail {
        let price = draw.int(50, 4999) as f64 / 100.0;
        total += price;
        let name = pick(draw, ITEMS, "ITEM");
        let p = format!("{price:.2}");
        let gap = n.saturating_sub(name.len() + p.len()).max(1);
        let line: String = format!("{name}{}{p}", " ".repeat(gap))
            .chars()
            .take(n)
            .collect();
        marks.push(text(line, margin, y, cell, ink, TextRole::Table));
        y += pitch;
    }
    marks.push(text(dashes, margin, y, cell, ink, TextRole::Body));
    y += pitch;
    let t = format!("{total:.2}");
    let gap = n.saturating_sub(5 + t.len()).max(1);
    let line: String = format!("TOTAL{}{t}", " ".repeat(gap))
        .chars()
        .take(n)
        .collect();
    marks.push(text(line, margin, y, cell, ink, TextRole::Table));
    y += 2.0 * pitch;
    let thanks = "THANK YOU!";
    marks.push(text(
        thanks.into(),
        centred(thanks, cell),
        y,
        cell,
        ink,
        TextRole::Footer,
    ));

    let shade = draw.uniform(232.0, 246.0);
    Page {
        kind,
        paper: Rgb8([shade as u8, shade as u8, (shade - 3.0) as u8]),
        marks,
    }
}

/// An ID-1 card: a coloured band with a title, a chip, the holder's name and a number.
fn card(draw: &mut Draw) -> Page {
    let kind = PageKind::Card;
    let (w, h) = kind.size_mm();
    let brand = pick(draw, BRANDS, Rgb8([20, 90, 170]));
    let band_h = draw.uniform(11.0, 16.0);
    let margin = 5.0;
    let mut marks = vec![block(0.0, 0.0, w, band_h, brand, BlockRole::Band)];
    let title = pick(
        draw,
        &["MEMBER CARD", "LIBRARY", "STAFF ID", "TRANSIT PASS"],
        "CARD",
    );
    let head_cell = draw.uniform(0.55, 0.75);
    let ty = (band_h - GLYPH_ROWS as f64 * head_cell) / 2.0;
    marks.push(text(
        title.into(),
        margin,
        ty,
        head_cell,
        Rgb8([250, 250, 250]),
        TextRole::Heading,
    ));
    marks.push(block(
        margin + 2.0,
        band_h + 5.0,
        11.0,
        8.5,
        Rgb8([200, 170, 80]),
        BlockRole::Chip,
    ));
    let cell = draw.uniform(0.38, 0.48);
    let ink = Rgb8([30, 30, 34]);
    let number = format!(
        "{:04} {:04} {:04} {:04}",
        draw.int(1000, 9999),
        draw.int(0, 9999),
        draw.int(0, 9999),
        draw.int(0, 9999)
    );
    let name = pick(draw, NAMES, "A N OTHER");
    let valid = format!("VALID {:02}/{:02}", draw.int(1, 12), draw.int(26, 35));
    let lines = [number, name.to_string(), valid];
    let pitch = cell * 11.0;
    let mut y = h - margin - lines.len() as f64 * pitch;
    for line in lines {
        let line: String = line
            .chars()
            .take(chars_in(w - 2.0 * margin, cell))
            .collect();
        marks.push(text(line, margin, y, cell, ink, TextRole::Body));
        y += pitch;
    }
    let base = draw.uniform(225.0, 248.0);
    Page {
        kind,
        paper: Rgb8([base as u8, (base - 2.0) as u8, (base - 6.0) as u8]),
        marks,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::unsupported_char;

    fn kinds() -> [PageKind; 6] {
        [
            PageKind::A4,
            PageKind::Letter,
            PageKind::Legal,
            PageKind::A5,
            PageKind::Receipt {
                width_mm: 80.0,
                length_mm: 200.0,
            },
            PageKind::Card,
        ]
    }

    #[test]
    fn printed_text_is_drawable_and_stays_inside_the_page() {
        for seed in 0..40 {
            for kind in kinds() {
                let p = page(kind, &mut Draw::new(seed));
                let (w, h) = kind.size_mm();
                assert!(p.text_lines().count() >= 3, "{kind:?} seed {seed}");
                for line in p.text_lines() {
                    assert_eq!(unsupported_char(&line.text), None, "{:?}", line.text);
                    assert!(line.x_mm >= 0.0 && line.y_mm >= 0.0, "{line:?}");
                    assert!(line.x_mm + line.width_mm() <= w + 1e-9, "{kind:?} {line:?}");
                    assert!(
                        line.y_mm + line.height_mm() <= h + 1e-9,
                        "{kind:?} {line:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn no_two_marks_overlap_on_a_document() {
        for seed in 0..40 {
            for kind in [PageKind::A4, PageKind::A5, PageKind::Legal] {
                let p = page(kind, &mut Draw::new(seed));
                let boxes: Vec<_> = p
                    .marks
                    .iter()
                    .map(|m| match m {
                        Mark::Text(t) => (
                            t.x_mm,
                            t.y_mm,
                            t.x_mm + t.width_mm(),
                            t.y_mm + t.height_mm(),
                        ),
                        Mark::Block(b) => {
                            (b.x_mm, b.y_mm, b.x_mm + b.width_mm, b.y_mm + b.height_mm)
                        }
                    })
                    .collect();
                for (i, a) in boxes.iter().enumerate() {
                    for b in &boxes[i + 1..] {
                        let overlap = a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
                        assert!(!overlap, "{kind:?} seed {seed}: {a:?} {b:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn paragraphs_end_with_one_full_stop() {
        for seed in 0..30 {
            let p = page(PageKind::A4, &mut Draw::new(seed));
            for l in p.text_lines() {
                assert!(
                    !l.text.ends_with(",.") && !l.text.ends_with(".."),
                    "{:?}",
                    l.text
                );
            }
        }
    }

    #[test]
    fn sentences_start_with_a_capital() {
        for seed in 0..20 {
            let p = page(PageKind::A4, &mut Draw::new(seed));
            let body: Vec<&str> = p
                .text_lines()
                .filter(|l| l.role == TextRole::Body)
                .skip(1) // the date line
                .map(|l| l.text.as_str())
                .collect();
            let words: Vec<&str> = body.iter().flat_map(|l| l.split(' ')).collect();
            for pair in words.windows(2) {
                if pair[0].ends_with('.') {
                    let first = pair[1].chars().next().unwrap_or('A');
                    assert!(!first.is_ascii_lowercase(), "{pair:?}");
                }
            }
        }
    }

    #[test]
    fn body_text_lines_do_not_overlap() {
        for seed in 0..20 {
            let p = page(PageKind::A4, &mut Draw::new(seed));
            let mut body: Vec<_> = p
                .text_lines()
                .filter(|l| l.role == TextRole::Body)
                .collect();
            body.sort_by(|a, b| a.y_mm.total_cmp(&b.y_mm));
            for pair in body.windows(2) {
                assert!(
                    pair[1].y_mm >= pair[0].y_mm + pair[0].height_mm(),
                    "{pair:?}"
                );
            }
        }
    }
}
