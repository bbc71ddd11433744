//! Importing a grain from a picture: a binary silhouette (dark grain on a
//! light background, or opaque on transparent), one grain per image. The
//! largest 4-connected dark region is traced along its pixel edges, the
//! staircase is smoothed by a moving average over about 1 % of the boundary
//! and resampled, giving the outline that is then fitted like any other.

use crate::geometry::Outline;
use crate::math::{Real, Vec2};
use std::path::Path;

/// Why an image gives no outline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImageError {
    /// The file is not a readable PNG.
    #[error("not a readable PNG: {0}")]
    Decode(String),
    /// No grain pixels.
    #[error("no grain in the image: every pixel is background (a grain is dark, or opaque, on a light or transparent background)")]
    Empty,
    /// The grain touches the border, so its outline is cut.
    #[error("the grain touches the image border; leave a margin around it")]
    TouchesBorder,
    /// Too small to outline.
    #[error("the grain is only {0} pixels; at least 64 are needed for an outline")]
    TooSmall(usize),
}

/// A binary mask: `true` for grain.
pub struct Mask {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major, top row first.
    pub grain: Vec<bool>,
}

/// Reads a PNG into a mask: a pixel is grain when opaque (alpha ≥ 128) and
/// dark (luminance < 128).
pub fn read_png(path: &Path) -> Result<Mask, ImageError> {
    let bytes =
        crate::io::input::read_bytes(path).map_err(|e| ImageError::Decode(e.to_string()))?;
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder
        .read_info()
        .map_err(|e| ImageError::Decode(e.to_string()))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| ImageError::Decode(e.to_string()))?;
    let (w, h) = (info.width as usize, info.height as usize);
    let channels = info.color_type.samples();
    let mut grain = Vec::with_capacity(w * h);
    for y in 0..h {
        let row = &buf[y * info.line_size..];
        for x in 0..w {
            let px = &row[x * channels..(x + 1) * channels];
            let (lum, alpha) = match channels {
                1 => (px[0] as u32, 255),
                2 => (px[0] as u32, px[1] as u32),
                3 => (
                    (px[0] as u32 * 299 + px[1] as u32 * 587 + px[2] as u32 * 114) / 1000,
                    255,
                ),
                _ => (
                    (px[0] as u32 * 299 + px[1] as u32 * 587 + px[2] as u32 * 114) / 1000,
                    px[3] as u32,
                ),
            };
            grain.push(alpha >= 128 && lum < 128);
        }
    }
    Ok(Mask {
        width: w,
        height: h,
        grain,
    })
}

/// The outline of the mask's largest grain region, in pixel units with `y`
/// up, resampled to `points` points.
pub fn outline_of(mask: &Mask, points: usize) -> Result<Outline, ImageError> {
    let (w, h) = (mask.width, mask.height);
    // Largest 4-connected component.
    let mut label = vec![0u32; w * h];
    let mut best = (0usize, 0u32);
    let mut next = 0u32;
    for start in 0..w * h {
        if !mask.grain[start] || label[start] != 0 {
            continue;
        }
        next += 1;
        let mut stack = vec![start];
        label[start] = next;
        let mut size = 0;
        while let Some(k) = stack.pop() {
            size += 1;
            let (x, y) = (k % w, k / w);
            let mut push = |nx: usize, ny: usize| {
                let j = ny * w + nx;
                if mask.grain[j] && label[j] == 0 {
                    label[j] = next;
                    stack.push(j);
                }
            };
            if x > 0 {
                push(x - 1, y);
            }
            if x + 1 < w {
                push(x + 1, y);
            }
            if y > 0 {
                push(x, y - 1);
            }
            if y + 1 < h {
                push(x, y + 1);
            }
        }
        if size > best.0 {
            best = (size, next);
        }
    }
    if best.0 == 0 {
        return Err(ImageError::Empty);
    }
    if best.0 < 64 {
        return Err(ImageError::TooSmall(best.0));
    }
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < w
            && (y as usize) < h
            && label[y as usize * w + x as usize] == best.1
    };
    for x in 0..w as i64 {
        if inside(x, 0) || inside(x, h as i64 - 1) {
            return Err(ImageError::TouchesBorder);
        }
    }
    for y in 0..h as i64 {
        if inside(0, y) || inside(w as i64 - 1, y) {
            return Err(ImageError::TouchesBorder);
        }
    }
    // Trace the boundary along pixel edges, keeping the grain on the left
    // (counter-clockwise in a y-up frame). Corners are pixel corners; rows
    // count downwards in the image, so flip y at the end. With 4-connected
    // regions, at a corner where two grain pixels touch diagonally we turn
    // right (keeping the diagonal pixel outside), so the path is simple.
    let first = (0..w * h)
        .find(|&k| label[k] == best.1)
        .expect("the component is not empty");
    let (sx, sy) = ((first % w) as i64, (first / w) as i64);
    // Start at the top-left corner of the first pixel, heading down (y grows
    // downwards), which keeps the grain on the left in image coordinates.
    let (mut x, mut y, mut dx, mut dy) = (sx, sy, 0i64, 1i64);
    let mut corners = vec![(x, y)];
    let limit = 4 * (w + 1) * (h + 1);
    loop {
        if corners.len() > limit {
            return Err(ImageError::Decode(
                "the boundary trace did not close".into(),
            ));
        }
        x += dx;
        y += dy;
        if (x, y) == (sx, sy) {
            break;
        }
        corners.push((x, y));
        // Pixels ahead-left and ahead-right of the corner we reached, in
        // image coordinates: with heading (dx, dy), left is (dy, -dx).
        let pixel = |cx: i64, cy: i64, ax: i64, ay: i64| -> bool {
            // The pixel whose corner (cx, cy) lies at its offset (ax, ay)∈{0,-1}.
            inside(cx + ax, cy + ay)
        };
        let (lx, ly) = (dy, -dx);
        // Offsets of the ahead-left and ahead-right pixels from the corner.
        let ahead_left = pixel(
            x,
            y,
            ((dx + lx) - 1).div_euclid(2),
            ((dy + ly) - 1).div_euclid(2),
        );
        let ahead_right = pixel(
            x,
            y,
            ((dx - lx) - 1).div_euclid(2),
            ((dy - ly) - 1).div_euclid(2),
        );
        if ahead_left && !ahead_right {
            // Straight on along the edge.
        } else if !ahead_left {
            // Turn left.
            (dx, dy) = (lx, ly);
        } else {
            // Both ahead: turn right.
            (dx, dy) = (-lx, -ly);
        }
    }
    // Smooth the pixel staircase with a circular moving average (a window
    // of about 1 % of the boundary, at least 5 corners) so that pixel steps
    // do not read as angularity.
    let m = corners.len();
    let half = (m / 200).max(2);
    let pts: Vec<Vec2> = (0..m)
        .map(|i| {
            let mut c = Vec2::zeros();
            for k in 0..=2 * half {
                let (cx, cy) = corners[(i + m + k - half) % m];
                c += Vec2::new(cx as Real, -(cy as Real));
            }
            c / (2 * half + 1) as Real
        })
        .collect();
    let staircase =
        Outline::new(pts).map_err(|e| ImageError::Decode(format!("traced outline: {e}")))?;
    Outline::new(staircase.resample(points))
        .map_err(|e| ImageError::Decode(format!("resampled outline: {e}")))
}
