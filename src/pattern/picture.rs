//! The pictures of image fields (`[[tiling.vary]] field = "image"`),
//! read when a pattern is loaded and kept with it as grey values.

/// A picture's grey values, rows from the top, for an image field.
#[derive(Clone, Debug, PartialEq)]
pub struct Grey {
    pub width: u32,
    pub height: u32,
    /// 0 black to 255 white, row after row.
    pub pixels: Vec<u8>,
}

/// Most pixels a field's picture may have (a 4096 × 4096 picture).
pub const MAX_PIXELS: u64 = 4096 * 4096;

impl Grey {
    /// Read a picture file (PNG) as grey values (its luma; transparency
    /// is ignored).
    pub fn read(path: &std::path::Path) -> Result<Grey, String> {
        let r = image::ImageReader::open(path)
            .map_err(|e| e.to_string())?
            .with_guessed_format()
            .map_err(|e| e.to_string())?;
        let d = r.into_decoder().map_err(|e| e.to_string())?;
        let (w, h) = image::ImageDecoder::dimensions(&d);
        if w == 0 || h == 0 || w as u64 * h as u64 > MAX_PIXELS {
            return Err(format!(
                "the picture is {w} × {h} pixels (at most 4096 × 4096)"
            ));
        }
        let img = image::DynamicImage::from_decoder(d)
            .map_err(|e| e.to_string())?
            .to_luma8();
        Ok(Grey {
            width: img.width(),
            height: img.height(),
            pixels: img.into_raw(),
        })
    }

    /// The grey value in [0, 1] at (u, v) across the picture, u from its
    /// left edge (0) to its right (1), v from its bottom (0) to its top
    /// (1), between the pixel centres bilinearly; outside, the nearest
    /// edge's.
    pub fn at(&self, u: f64, v: f64) -> f64 {
        let (w, h) = (self.width as usize, self.height as usize);
        let x = (u.clamp(0.0, 1.0) * w as f64 - 0.5).clamp(0.0, (w - 1) as f64);
        let y = ((1.0 - v.clamp(0.0, 1.0)) * h as f64 - 0.5).clamp(0.0, (h - 1) as f64);
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (fx, fy) = (x - x0 as f64, y - y0 as f64);
        let px = |x: usize, y: usize| self.pixels[y * w + x] as f64 / 255.0;
        let top = px(x0, y0) + fx * (px(x1, y0) - px(x0, y0));
        let bottom = px(x0, y1) + fx * (px(x1, y1) - px(x0, y1));
        top + fy * (bottom - top)
    }
}

/// The picture an image field read, kept with the pattern.
pub type Picture = super::attached::Attached<Grey>;

impl super::attached::Brief for Grey {
    const NAME: &'static str = "Picture";
    fn brief(&self) -> String {
        format!("{} × {}", self.width, self.height)
    }
}
