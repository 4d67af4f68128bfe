//! A decoded image as map_server sees it: 8-bit samples, one or three colour channels, and
//! maybe alpha. Row 0 is the top of the image.

/// An 8-bit image, row 0 on top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Raster {
    pub width: usize,
    pub height: usize,
    /// 1 (grey) or 3 (red, green, blue).
    pub colour_channels: usize,
    /// Whether each pixel carries an alpha sample after its colour samples.
    pub has_alpha: bool,
    /// Row-major samples, `channels()` per pixel.
    pub samples: Vec<u8>,
}

impl Raster {
    /// A grey image without alpha.
    pub fn grey(width: usize, height: usize, samples: Vec<u8>) -> Self {
        Self {
            width,
            height,
            colour_channels: 1,
            has_alpha: false,
            samples,
        }
    }

    /// Samples per pixel.
    pub fn channels(&self) -> usize {
        self.colour_channels + usize::from(self.has_alpha)
    }

    /// The samples of the pixel in column `col` of row `row` (row 0 on top).
    pub fn pixel(&self, col: usize, row: usize) -> &[u8] {
        let n = self.channels();
        let start = (row * self.width + col) * n;
        &self.samples[start..start + n]
    }

    /// The mean of the pixel's samples: of its colour samples only, or of every sample,
    /// alpha included, when `include_alpha` (map_server's trinary mode averages that way).
    pub fn mean(&self, col: usize, row: usize, include_alpha: bool) -> f64 {
        let pixel = self.pixel(col, row);
        let used = if include_alpha {
            pixel
        } else {
            &pixel[..self.colour_channels]
        };
        let sum: u32 = used.iter().map(|&s| u32::from(s)).sum();
        f64::from(sum) / used.len() as f64
    }
}

/// Decodes a PNG into a [`Raster`], refusing images over the size limit before decoding.
pub(crate) fn decode_png(bytes: &[u8], file: &str) -> Result<Raster, super::FormatError> {
    use image::{ColorType, ImageFormat, ImageReader};
    use std::io::Cursor;

    let bad = |error: image::ImageError| {
        super::file_error(file, format!("not a readable PNG image: {error}"))
    };
    let reader = || ImageReader::with_format(Cursor::new(bytes), ImageFormat::Png);
    let (width, height) = reader().into_dimensions().map_err(bad)?;
    let (width, height) = (width as usize, height as usize);
    super::check_size(width, height, file)?;
    let image = reader().decode().map_err(bad)?;
    let grey = matches!(
        image.color(),
        ColorType::L8 | ColorType::La8 | ColorType::L16 | ColorType::La16
    );
    let has_alpha = image.color().has_alpha();
    // 16-bit images come down to 8 bits here, as SDL_image and GraphicsMagick hand
    // map_server 8-bit quanta.
    let (colour_channels, samples) = match (grey, has_alpha) {
        (true, false) => (1, image.to_luma8().into_raw()),
        (true, true) => (1, image.to_luma_alpha8().into_raw()),
        (false, false) => (3, image.to_rgb8().into_raw()),
        (false, true) => (3, image.to_rgba8().into_raw()),
    };
    Ok(Raster {
        width,
        height,
        colour_channels,
        has_alpha,
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_includes_alpha_only_when_asked() {
        let raster = Raster {
            width: 1,
            height: 1,
            colour_channels: 3,
            has_alpha: true,
            samples: vec![30, 60, 90, 0],
        };
        assert_eq!(raster.mean(0, 0, false), 60.0);
        assert_eq!(raster.mean(0, 0, true), 45.0);
    }

    #[test]
    fn png_decodes_grey_and_colour_with_row_zero_on_top() {
        let mut grey = image::GrayImage::new(2, 2);
        grey.put_pixel(1, 0, image::Luma([7]));
        let mut bytes = Vec::new();
        grey.write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .expect("encode");
        let raster = decode_png(&bytes, "g.png").expect("decode");
        assert_eq!((raster.width, raster.height, raster.channels()), (2, 2, 1));
        assert_eq!(raster.pixel(1, 0), &[7]);

        let mut rgba = image::RgbaImage::new(1, 2);
        rgba.put_pixel(0, 1, image::Rgba([1, 2, 3, 4]));
        let mut bytes = Vec::new();
        rgba.write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .expect("encode");
        let raster = decode_png(&bytes, "c.png").expect("decode");
        assert_eq!(raster.channels(), 4);
        assert_eq!(raster.pixel(0, 1), &[1, 2, 3, 4]);
    }

    #[test]
    fn garbage_is_not_a_png() {
        let error = decode_png(b"P5 not a png", "x.png").unwrap_err();
        assert_eq!(error.file, "x.png");
    }
}
