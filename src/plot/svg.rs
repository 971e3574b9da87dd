//! A small SVG writer: the few elements a figure needs (lines, polylines with an optional dash pattern, rectangles,
//! circles, text), each series in a group of its own with a class, so a reader (or a test) can tell them apart.

use std::fmt::Write;

/// A line's look: colour, width in px and an optional dash pattern (SVG `stroke-dasharray`, e.g. "6 4").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    pub color: &'static str,
    pub width: f64,
    pub dash: Option<&'static str>,
}

/// Where a text is anchored horizontally.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// An SVG document being written, in px with the origin at the top left.
pub struct Svg {
    body: String,
    width: f64,
    height: f64,
}

/// A coordinate with at most one decimal: finer than a pixel needs, and short.
fn px(value: f64) -> String {
    let rounded = (value * 10.0).round() / 10.0;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        format!("{rounded}")
    }
}

/// Text with the characters XML reserves escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn stroke_attributes(stroke: &Stroke) -> String {
    let mut text = format!(
        r#"stroke="{}" stroke-width="{}""#,
        stroke.color,
        px(stroke.width)
    );
    if let Some(dash) = stroke.dash {
        write!(text, r#" stroke-dasharray="{dash}""#).expect("writing to a String");
    }
    text
}

impl Svg {
    pub fn new(width: f64, height: f64) -> Svg {
        Svg {
            body: String::new(),
            width,
            height,
        }
    }

    /// Opens a group; every `open` needs a `close`.
    pub fn open(&mut self, class: &str) {
        writeln!(self.body, r#"<g class="{}">"#, escape(class)).expect("writing to a String");
    }

    /// Opens a group whose drawing is clipped to a rectangle, so no curve crosses the plot's frame.
    pub fn open_clipped(&mut self, class: &str, id: &str, a: (f64, f64), b: (f64, f64)) {
        writeln!(
            self.body,
            r#"<clipPath id="{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
            px(a.0.min(b.0)),
            px(a.1.min(b.1)),
            px((a.0 - b.0).abs()),
            px((a.1 - b.1).abs())
        )
        .expect("writing to a String");
        writeln!(
            self.body,
            r#"<g class="{}" clip-path="url(#{id})">"#,
            escape(class)
        )
        .expect("writing to a String");
    }

    pub fn close(&mut self) {
        self.body.push_str("</g>\n");
    }

    /// A title for the group just opened (shown as a tooltip by browsers, read by screen readers).
    pub fn title(&mut self, text: &str) {
        writeln!(self.body, "<title>{}</title>", escape(text)).expect("writing to a String");
    }

    pub fn line(&mut self, from: (f64, f64), to: (f64, f64), stroke: &Stroke) {
        writeln!(
            self.body,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" {}/>"#,
            px(from.0),
            px(from.1),
            px(to.0),
            px(to.1),
            stroke_attributes(stroke)
        )
        .expect("writing to a String");
    }

    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: &Stroke) {
        let mut coordinates = String::with_capacity(points.len() * 12);
        for (i, &(x, y)) in points.iter().enumerate() {
            if i > 0 {
                coordinates.push(' ');
            }
            write!(coordinates, "{},{}", px(x), px(y)).expect("writing to a String");
        }
        writeln!(
            self.body,
            r#"<polyline fill="none" stroke-linejoin="round" {} points="{coordinates}"/>"#,
            stroke_attributes(stroke)
        )
        .expect("writing to a String");
    }

    /// A filled rectangle between two corners (in any order), optionally translucent.
    pub fn rect(&mut self, a: (f64, f64), b: (f64, f64), fill: &str, opacity: f64) {
        let (x, y) = (a.0.min(b.0), a.1.min(b.1));
        let (w, h) = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
        let opacity = if opacity < 1.0 {
            format!(r#" fill-opacity="{opacity}""#)
        } else {
            String::new()
        };
        writeln!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"{opacity}/>"#,
            px(x),
            px(y),
            px(w),
            px(h)
        )
        .expect("writing to a String");
    }

    /// An outlined rectangle (the plot frame).
    pub fn frame(&mut self, a: (f64, f64), b: (f64, f64), stroke: &Stroke) {
        let (x, y) = (a.0.min(b.0), a.1.min(b.1));
        writeln!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" {}/>"#,
            px(x),
            px(y),
            px((a.0 - b.0).abs()),
            px((a.1 - b.1).abs()),
            stroke_attributes(stroke)
        )
        .expect("writing to a String");
    }

    pub fn circle(&mut self, centre: (f64, f64), radius: f64, fill: &str) {
        writeln!(
            self.body,
            r#"<circle cx="{}" cy="{}" r="{}" fill="{fill}" stroke="black" stroke-width="0.8"/>"#,
            px(centre.0),
            px(centre.1),
            px(radius)
        )
        .expect("writing to a String");
    }

    /// A text whose baseline sits at `at.1`, with a class naming its role (`tick-x`, `axis-title`, ...).
    pub fn text(&mut self, at: (f64, f64), anchor: Anchor, size: f64, class: &str, text: &str) {
        self.write_text(at, anchor, size, class, text, "");
    }

    /// A text centred vertically on `at.1` (a y tick label level with its tick).
    pub fn text_centred(
        &mut self,
        at: (f64, f64),
        anchor: Anchor,
        size: f64,
        class: &str,
        text: &str,
    ) {
        self.write_text(at, anchor, size, class, text, r#" dy="0.35em""#);
    }

    /// A text turned by `rotate` degrees about `at` (the y axis's title).
    pub fn text_turned(
        &mut self,
        at: (f64, f64),
        anchor: Anchor,
        size: f64,
        class: &str,
        text: &str,
        rotate: f64,
    ) {
        let transform = format!(r#" transform="rotate({rotate} {} {})""#, px(at.0), px(at.1));
        self.write_text(at, anchor, size, class, text, &transform);
    }

    fn write_text(
        &mut self,
        at: (f64, f64),
        anchor: Anchor,
        size: f64,
        class: &str,
        text: &str,
        extra: &str,
    ) {
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        writeln!(
            self.body,
            r#"<text class="{class}" x="{}" y="{}" font-size="{}" text-anchor="{anchor}"{extra}>{}</text>"#,
            px(at.0),
            px(at.1),
            px(size),
            escape(text)
        )
        .expect("writing to a String");
    }

    /// The whole document.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
             font-family=\"Helvetica, Arial, sans-serif\">\n\
             <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = px(self.width),
            h = px(self.height)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_coordinates_are_short() {
        let mut svg = Svg::new(100.0, 50.0);
        svg.text((1.04, 2.0), Anchor::Start, 12.0, "t", "a < b & c");
        let doc = svg.finish();
        assert!(doc.contains(">a &lt; b &amp; c</text>"), "{doc}");
        assert!(doc.contains(r#"x="1" y="2""#), "{doc}");
    }
}
