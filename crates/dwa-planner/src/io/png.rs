//! Plain PNG maps: one cell per pixel, image row 0 on top, a pixel whose
//! colour samples average below 128 (on 0–255) is an obstacle. Alpha is ignored: what is
//! drawn dark is a wall whatever its opacity. The resolution comes from the caller
//! ([`DEFAULT_PNG_RESOLUTION_M`] unless named), the origin is (0, 0), and there is no start
//! or goal.

use std::path::Path;

use super::raster::{decode_png, Raster};
use super::{
    check_resolution, read_bytes, stem_name, FormatError, ImportedMap, DEFAULT_PNG_RESOLUTION_M,
};
use crate::grid::Grid;

/// The mean (0–255) below which a pixel is an obstacle.
pub const DARK_BELOW: f64 = 128.0;

/// Reads a PNG map.
pub fn load_png_map(path: &Path, resolution_m: Option<f64>) -> Result<ImportedMap, FormatError> {
    let file = path.display().to_string();
    let resolution_m = resolution_m.unwrap_or(DEFAULT_PNG_RESOLUTION_M);
    check_resolution(resolution_m, &file)?;
    let raster = decode_png(&read_bytes(path)?, &file)?;
    Ok(ImportedMap {
        name: stem_name(path),
        grid: grid_from_dark_pixels(&raster, resolution_m),
        start: None,
        goal: None,
    })
}

/// Decodes PNG bytes into a grid: dark pixels are obstacles.
pub fn parse_png_map(bytes: &[u8], file: &str, resolution_m: f64) -> Result<Grid, FormatError> {
    check_resolution(resolution_m, file)?;
    Ok(grid_from_dark_pixels(
        &decode_png(bytes, file)?,
        resolution_m,
    ))
}

fn grid_from_dark_pixels(raster: &Raster, resolution_m: f64) -> Grid {
    let mut grid = Grid::new(raster.width, raster.height, resolution_m, [0.0, 0.0]);
    for row in 0..raster.height {
        let iy = raster.height - 1 - row;
        for col in 0..raster.width {
            if raster.mean(col, row, false) < DARK_BELOW {
                grid.set(col, iy, true);
            }
        }
    }
    grid
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::test_dir::TempDir;

    #[test]
    fn png_map_loads_dark_pixels_as_obstacles_with_y_flip() {
        let dir = TempDir::new("png");
        // 3 × 2: top row black, mid grey 127 (dark), transparent black; bottom row white,
        // grey 128 (light), red (mean 85, dark).
        let mut image = image::RgbaImage::from_pixel(3, 2, image::Rgba([255, 255, 255, 255]));
        image.put_pixel(0, 0, image::Rgba([0, 0, 0, 255]));
        image.put_pixel(1, 0, image::Rgba([127, 127, 127, 255]));
        image.put_pixel(2, 0, image::Rgba([0, 0, 0, 0]));
        image.put_pixel(1, 1, image::Rgba([128, 128, 128, 255]));
        image.put_pixel(2, 1, image::Rgba([255, 0, 0, 255]));
        let path = dir.join("floor.png");
        image.save(&path).expect("png");

        let map = load_png_map(&path, None).expect("loads");
        assert_eq!(map.name, "floor");
        let grid = &map.grid;
        assert_eq!((grid.width(), grid.height()), (3, 2));
        assert_eq!(grid.resolution_m(), DEFAULT_PNG_RESOLUTION_M);
        let top = [true, true, true];
        let bottom = [false, false, true];
        for ix in 0..3 {
            assert_eq!(grid.is_obstacle(ix, 1), top[ix], "top {ix}");
            assert_eq!(grid.is_obstacle(ix, 0), bottom[ix], "bottom {ix}");
        }
        let coarse = load_png_map(&path, Some(1.5)).expect("loads");
        assert_eq!(coarse.grid.max_corner_m(), [4.5, 3.0]);
    }

    #[test]
    fn bad_png_and_bad_resolution_name_the_file() {
        let dir = TempDir::new("png-bad");
        let path = dir.join("broken.png");
        std::fs::write(&path, b"\x89PNG\r\n\x1a\nbroken").expect("write");
        let error = load_png_map(&path, None).unwrap_err();
        assert!(error.file.ends_with("broken.png"), "{error}");
        let error = parse_png_map(b"", "x.png", -1.0).unwrap_err();
        assert!(error.message.contains("resolution"), "{error}");
        let missing = load_png_map(&dir.join("none.png"), None).unwrap_err();
        assert!(missing.message.contains("cannot read"), "{missing}");
    }
}
