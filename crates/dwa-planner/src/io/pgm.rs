//! Netpbm grey images: read `P5` (binary, 8- or 16-bit) and `P2` (ASCII), with `#` comments in
//! the header; write `P5` 8-bit. Row 0 is the top of the image.
//!
//! A `maxval` other than 255 is scaled to 0–255 with integer arithmetic, `v · 255 / maxval`,
//! as SDL_image does for map_server, so that the map_server thresholds see the same numbers.

use super::raster::Raster;
use super::{check_size, file_error, line_error, FormatError};

/// Where the tokenizer stands: byte offset and 1-based line.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl<'a> Cursor<'a> {
    /// Skips whitespace and `#` comments (to the end of their line).
    fn skip_space(&mut self) {
        while let Some(&byte) = self.bytes.get(self.at) {
            if byte == b'#' {
                while let Some(&b) = self.bytes.get(self.at) {
                    if b == b'\n' {
                        break;
                    }
                    self.at += 1;
                }
            } else if byte.is_ascii_whitespace() {
                if byte == b'\n' {
                    self.line += 1;
                }
                self.at += 1;
            } else {
                break;
            }
        }
    }

    /// The next whitespace-separated token, after skipping space and comments.
    fn token(&mut self) -> Option<&'a [u8]> {
        self.skip_space();
        let start = self.at;
        while let Some(&byte) = self.bytes.get(self.at) {
            if byte.is_ascii_whitespace() || byte == b'#' {
                break;
            }
            self.at += 1;
        }
        (self.at > start).then(|| &self.bytes[start..self.at])
    }

    /// The next token as a number, with an error naming `what` and the line.
    fn number(&mut self, file: &str, what: &str) -> Result<usize, FormatError> {
        let line = {
            self.skip_space();
            self.line
        };
        let token = self
            .token()
            .ok_or_else(|| line_error(file, line, format!("the file ends before the {what}")))?;
        std::str::from_utf8(token)
            .ok()
            .and_then(|text| text.parse::<usize>().ok())
            .ok_or_else(|| {
                line_error(
                    file,
                    line,
                    format!(
                        "expected the {what} (a whole number), found {:?}",
                        String::from_utf8_lossy(token)
                    ),
                )
            })
    }
}

/// Whether `bytes` start like a PGM file (`P2` or `P5`).
pub fn looks_like_pgm(bytes: &[u8]) -> bool {
    matches!(bytes.get(..2), Some(b"P2") | Some(b"P5"))
}

/// Decodes a `P2` or `P5` image.
pub(crate) fn decode_pgm(bytes: &[u8], file: &str) -> Result<Raster, FormatError> {
    let mut cursor = Cursor {
        bytes,
        at: 0,
        line: 1,
    };
    let binary = match cursor.token() {
        Some(b"P5") => true,
        Some(b"P2") => false,
        _ => {
            return Err(line_error(
                file,
                1,
                "not a PGM image: it must start with P5 (binary) or P2 (ASCII)",
            ))
        }
    };
    let width = cursor.number(file, "width")?;
    let height = cursor.number(file, "height")?;
    check_size(width, height, file)?;
    let maxval_line = {
        cursor.skip_space();
        cursor.line
    };
    let maxval = cursor.number(file, "maximum grey value")?;
    if maxval == 0 || maxval > 65535 {
        return Err(line_error(
            file,
            maxval_line,
            format!("the maximum grey value must be 1 to 65535, not {maxval}"),
        ));
    }
    let scale = |value: usize| -> u8 {
        // value ≤ maxval is checked by the callers, so the result is at most 255.
        (value * 255 / maxval) as u8
    };
    let count = width * height;
    let mut samples = Vec::with_capacity(count);
    if binary {
        // Exactly one whitespace byte separates the header from the raster.
        match bytes.get(cursor.at) {
            Some(byte) if byte.is_ascii_whitespace() => cursor.at += 1,
            _ => {
                return Err(line_error(
                    file,
                    cursor.line,
                    "expected one whitespace byte after the maximum grey value",
                ))
            }
        }
        let bytes_per_sample = if maxval < 256 { 1 } else { 2 };
        let raster = &bytes[cursor.at..];
        if raster.len() < count * bytes_per_sample {
            return Err(file_error(
                file,
                format!(
                    "the image data is too short: {width} × {height} pixels need {} bytes, the file has {}",
                    count * bytes_per_sample,
                    raster.len()
                ),
            ));
        }
        for index in 0..count {
            let value = if bytes_per_sample == 1 {
                usize::from(raster[index])
            } else {
                usize::from(raster[2 * index]) << 8 | usize::from(raster[2 * index + 1])
            };
            if value > maxval {
                return Err(file_error(
                    file,
                    format!(
                        "pixel {} of row {} is {value}, above the maximum grey value {maxval}",
                        index % width + 1,
                        index / width + 1
                    ),
                ));
            }
            samples.push(scale(value));
        }
    } else {
        for index in 0..count {
            let line = {
                cursor.skip_space();
                cursor.line
            };
            let what = format!(
                "grey value of pixel {} of row {}",
                index % width + 1,
                index / width + 1
            );
            let value = cursor.number(file, &what)?;
            if value > maxval {
                return Err(line_error(
                    file,
                    line,
                    format!("{what} is {value}, above the maximum grey value {maxval}"),
                ));
            }
            samples.push(scale(value));
        }
    }
    Ok(Raster::grey(width, height, samples))
}

/// Encodes an 8-bit grey image (row 0 on top, `width · height` samples) as `P5`, with one
/// comment line.
pub fn encode_pgm_p5(width: usize, height: usize, samples: &[u8], comment: &str) -> Vec<u8> {
    let comment: String = comment
        .chars()
        .filter(|&c| c != '\n' && c != '\r')
        .collect();
    let mut bytes = format!("P5\n# {comment}\n{width} {height}\n255\n").into_bytes();
    bytes.extend_from_slice(samples);
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p5_with_comments_reads_rows_top_first() {
        let mut bytes = b"P5\n# a comment\n3 # inline\n2\n255\n".to_vec();
        bytes.extend_from_slice(&[0, 10, 20, 30, 40, 254]);
        let raster = decode_pgm(&bytes, "a.pgm").expect("P5");
        assert_eq!((raster.width, raster.height), (3, 2));
        assert_eq!(raster.pixel(2, 0), &[20]);
        assert_eq!(raster.pixel(2, 1), &[254]);
    }

    #[test]
    fn p2_and_small_maxval_scale_as_sdl_image() {
        let text = b"P2\n2 2\n# max\n15\n0 15\n7\n 8\n";
        let raster = decode_pgm(text, "a.pgm").expect("P2");
        // 7 · 255 / 15 = 119, 8 · 255 / 15 = 136.
        assert_eq!(raster.samples, vec![0, 255, 119, 136]);
    }

    #[test]
    fn sixteen_bit_p5_is_scaled_to_eight_bits() {
        let mut bytes = b"P5 2 1 65535\n".to_vec();
        bytes.extend_from_slice(&[0xff, 0xff, 0x80, 0x00]);
        let raster = decode_pgm(&bytes, "a.pgm").expect("16-bit");
        assert_eq!(raster.samples, vec![255, (0x8000 * 255 / 65535) as u8]);
    }

    #[test]
    fn encode_then_decode_is_identity() {
        let samples = [0u8, 254, 205, 1, 2, 3];
        let bytes = encode_pgm_p5(2, 3, &samples, "x\ny");
        let raster = decode_pgm(&bytes, "a.pgm").expect("own output");
        assert_eq!((raster.width, raster.height), (2, 3));
        assert_eq!(raster.samples, samples);
    }

    #[test]
    fn malformed_headers_and_data_name_the_file_and_line() {
        let error = decode_pgm(b"P6\n1 1\n255\n\0", "c.pgm").unwrap_err();
        assert_eq!((error.file.as_str(), error.line), ("c.pgm", Some(1)));

        let error = decode_pgm(b"P5\n2\nx\n255\n", "w.pgm").unwrap_err();
        assert_eq!(error.line, Some(3), "{error}");
        assert!(error.message.contains("height"), "{error}");

        let error = decode_pgm(b"P5\n2 2\n255\n\x01\x02", "s.pgm").unwrap_err();
        assert!(error.message.contains("too short"), "{error}");

        let error = decode_pgm(b"P2\n2 1\n10\n3\n11\n", "v.pgm").unwrap_err();
        assert_eq!(error.line, Some(5), "{error}");
        assert!(error.message.contains("above the maximum"), "{error}");

        let error = decode_pgm(b"P2\n5000 1\n255\n", "big.pgm").unwrap_err();
        assert!(error.message.contains("4096"), "{error}");
    }
}
