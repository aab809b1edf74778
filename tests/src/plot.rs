//! A small log-log scatter plot written with the image crate (no font: the axes carry a tick
//! per decade, and the bench's table names every point).

use image::{Rgb, RgbImage};

/// One point of a plot.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// x value (> 0), e.g. frame time in ms.
    pub x: f64,
    /// y value (> 0), e.g. RMS error.
    pub y: f64,
    /// Marker colour.
    pub colour: [u8; 3],
    /// Filled square (true) or hollow square (false).
    pub filled: bool,
}

/// Indices of the Pareto-optimal points: no other point is at most as large in both x and y
/// and smaller in one.
pub fn pareto_front(points: &[Point]) -> Vec<usize> {
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            !points.iter().enumerate().any(|(j, q)| {
                j != i
                    && q.x <= points[i].x
                    && q.y <= points[i].y
                    && (q.x < points[i].x || q.y < points[i].y)
            })
        })
        .collect();
    front.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    front
}

fn line(img: &mut RgbImage, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: Rgb<u8>) {
    let steps = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
    for s in 0..=steps {
        let x = x0 + (x1 - x0) * s / steps;
        let y = y0 + (y1 - y0) * s / steps;
        if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
            img.put_pixel(x as u32, y as u32, c);
        }
    }
}

/// Draws `points` on log-log axes, joins the Pareto front with a red line, and saves a PNG.
pub fn save_pareto_plot(points: &[Point], path: &std::path::Path) -> image::ImageResult<()> {
    let (w, h, margin) = (800i64, 600i64, 60i64);
    let mut img = RgbImage::from_pixel(w as u32, h as u32, Rgb([255, 255, 255]));
    let finite: Vec<&Point> = points.iter().filter(|p| p.x > 0.0 && p.y > 0.0).collect();
    if finite.is_empty() {
        return img.save(path);
    }
    let lx = |v: f64| v.log10();
    let (mut x0, mut x1) = (f64::MAX, f64::MIN);
    let (mut y0, mut y1) = (f64::MAX, f64::MIN);
    for p in &finite {
        x0 = x0.min(lx(p.x));
        x1 = x1.max(lx(p.x));
        y0 = y0.min(lx(p.y));
        y1 = y1.max(lx(p.y));
    }
    let (x0, x1) = (x0.floor(), x1.ceil().max(x0.floor() + 1.0));
    let (y0, y1) = (y0.floor(), y1.ceil().max(y0.floor() + 1.0));
    let px = |v: f64| margin + ((lx(v) - x0) / (x1 - x0) * (w - 2 * margin) as f64) as i64;
    let py = |v: f64| h - margin - ((lx(v) - y0) / (y1 - y0) * (h - 2 * margin) as f64) as i64;
    let axis = Rgb([0, 0, 0]);
    line(
        &mut img,
        (margin, h - margin),
        (w - margin, h - margin),
        axis,
    );
    line(&mut img, (margin, margin), (margin, h - margin), axis);
    let grid = Rgb([220, 220, 220]);
    for d in x0 as i64..=x1 as i64 {
        let x = px(10f64.powi(d as i32));
        line(&mut img, (x, margin), (x, h - margin - 1), grid);
        line(&mut img, (x, h - margin), (x, h - margin + 8), axis);
    }
    for d in y0 as i64..=y1 as i64 {
        let y = py(10f64.powi(d as i32));
        line(&mut img, (margin + 1, y), (w - margin, y), grid);
        line(&mut img, (margin - 8, y), (margin, y), axis);
    }
    let front = pareto_front(points);
    let red = Rgb([220, 0, 0]);
    for pair in front.windows(2) {
        let (a, b) = (&points[pair[0]], &points[pair[1]]);
        line(&mut img, (px(a.x), py(a.y)), (px(b.x), py(b.y)), red);
    }
    for (i, p) in points.iter().enumerate() {
        if p.x <= 0.0 || p.y <= 0.0 {
            continue;
        }
        let (cx, cy) = (px(p.x), py(p.y));
        let r: i64 = if front.contains(&i) { 6 } else { 4 };
        for dy in -r..=r {
            for dx in -r..=r {
                let edge = dx.abs() == r || dy.abs() == r;
                if p.filled || edge {
                    let (x, y) = (cx + dx, cy + dy);
                    if x >= 0 && y >= 0 && x < w && y < h {
                        img.put_pixel(x as u32, y as u32, Rgb(p.colour));
                    }
                }
            }
        }
    }
    img.save(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_keeps_only_undominated_points() {
        let p = |x, y| Point {
            x,
            y,
            colour: [0, 0, 0],
            filled: true,
        };
        let pts = [
            p(1.0, 5.0),
            p(2.0, 2.0),
            p(3.0, 3.0),
            p(4.0, 1.0),
            p(2.0, 6.0),
        ];
        assert_eq!(pareto_front(&pts), vec![0, 1, 3]);
    }
}
