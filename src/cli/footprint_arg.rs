//! `--footprint`: the robot's shape on the command line.
//!
//! Short forms for typing, and the RON form of parameter and settings files for pasting:
//!
//! - `disc` — the disc of the robot radius (the default);
//! - `rect:LENGTH,WIDTH[,OFFSET]` — a rectangle along the robot's x axis, metres, the rotation
//!   centre `OFFSET` ahead of its centre (default 0);
//! - `polygon:X,Y;X,Y;X,Y[;…]` — a convex polygon in the robot frame (x ahead, y left), metres;
//! - `Rectangle(length_m: 0.5, width_m: 0.3, center_offset_m: 0.0)`, `Polygon(vertices_m:
//!   [(0.3, 0.0), (-0.2, 0.2), (-0.2, -0.2)])`, `Disc` — the RON form.
//!
//! Every form is validated like the app's footprint, so a bad shape is refused with what is
//! wrong before any run starts.

use dwa_planner::Footprint;

/// Parses a `--footprint` value; the message says what is wrong (clap names the flag).
pub fn parse_footprint(text: &str) -> Result<Footprint, String> {
    let text = text.trim();
    let footprint = if text.eq_ignore_ascii_case("disc") {
        Footprint::Disc
    } else if let Some(numbers) = strip_prefix_ignore_case(text, "rect:") {
        rectangle(numbers)?
    } else if let Some(points) = strip_prefix_ignore_case(text, "polygon:") {
        polygon(points)?
    } else if text.starts_with(|c: char| c.is_ascii_uppercase()) {
        ron::from_str::<Footprint>(text).map_err(|error| format!("bad RON footprint: {error}"))?
    } else {
        return Err(format!(
            "'{text}' is not a footprint: use disc, rect:LENGTH,WIDTH[,OFFSET], \
             polygon:X,Y;X,Y;X,Y or the RON form (Rectangle(…), Polygon(…))"
        ));
    };
    footprint.validate()?;
    Ok(footprint)
}

fn strip_prefix_ignore_case<'t>(text: &'t str, prefix: &str) -> Option<&'t str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

fn number(text: &str, what: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{what} '{}' is not a number", text.trim()))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{what} must be finite, got {value}"))
    }
}

fn rectangle(numbers: &str) -> Result<Footprint, String> {
    let parts: Vec<&str> = numbers.split(',').collect();
    let (length, width, offset) = match parts.as_slice() {
        [l, w] => (l, w, None),
        [l, w, o] => (l, w, Some(o)),
        _ => {
            return Err(format!(
                "rect: takes LENGTH,WIDTH or LENGTH,WIDTH,OFFSET, got '{numbers}'"
            ))
        }
    };
    Ok(Footprint::Rectangle {
        length_m: number(length, "the length")?,
        width_m: number(width, "the width")?,
        center_offset_m: offset.map_or(Ok(0.0), |o| number(o, "the offset"))?,
    })
}

fn polygon(points: &str) -> Result<Footprint, String> {
    let vertices_m = points
        .split(';')
        .filter(|point| !point.trim().is_empty())
        .enumerate()
        .map(
            |(i, point)| match point.split(',').collect::<Vec<_>>().as_slice() {
                [x, y] => Ok([
                    number(x, &format!("vertex {} x", i + 1))?,
                    number(y, &format!("vertex {} y", i + 1))?,
                ]),
                _ => Err(format!("vertex {} '{}' is not X,Y", i + 1, point.trim())),
            },
        )
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Footprint::Polygon { vertices_m })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_parses_to_its_footprint() {
        assert_eq!(parse_footprint("disc"), Ok(Footprint::Disc));
        assert_eq!(parse_footprint(" Disc "), Ok(Footprint::Disc));
        let rect = Footprint::Rectangle {
            length_m: 0.5,
            width_m: 0.3,
            center_offset_m: 0.0,
        };
        assert_eq!(parse_footprint("rect:0.5,0.3"), Ok(rect.clone()));
        assert_eq!(
            parse_footprint("Rectangle(length_m: 0.5, width_m: 0.3, center_offset_m: 0.0)"),
            Ok(rect)
        );
        assert_eq!(
            parse_footprint("RECT:0.5, 0.3, -0.1"),
            Ok(Footprint::Rectangle {
                length_m: 0.5,
                width_m: 0.3,
                center_offset_m: -0.1,
            })
        );
        let triangle = Footprint::Polygon {
            vertices_m: vec![[0.3, 0.0], [-0.2, 0.2], [-0.2, -0.2]],
        };
        assert_eq!(
            parse_footprint("polygon:0.3,0;-0.2,0.2;-0.2,-0.2"),
            Ok(triangle.clone())
        );
        assert_eq!(
            parse_footprint("Polygon(vertices_m: [(0.3, 0.0), (-0.2, 0.2), (-0.2, -0.2)])"),
            Ok(triangle)
        );
    }

    #[test]
    fn bad_footprints_say_what_is_wrong() {
        let cases = [
            ("square", "is not a footprint"),
            ("rect:0.5", "LENGTH,WIDTH"),
            ("rect:0.5,wide", "the width 'wide' is not a number"),
            ("rect:0.5,0", "width_m must be positive"),
            ("rect:inf,0.3", "the length must be finite"),
            ("polygon:0,0;1,0", "at least 3 vertices"),
            ("polygon:0,0;1,0;1", "vertex 3 '1' is not X,Y"),
            ("polygon:0,0;1,0;0.2,0.2;0,1", "not convex"),
            ("Rectangle(length_m: 0.5)", "bad RON footprint"),
        ];
        for (text, expected) in cases {
            let message = parse_footprint(text).expect_err(text);
            assert!(message.contains(expected), "{text}: {message}");
        }
    }
}
