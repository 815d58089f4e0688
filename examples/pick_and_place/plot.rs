//! The pictures: the reward of one episode over time, its active leaves
//! shaded, and the learner's curve.
//!
//! Drawn with `plotters`, once on its SVG backend and once on its bitmap
//! backend (PNG). Text is drawn with DejaVu Sans, embedded in the program
//! (crate `dejavu`) and registered with `plotters`' `ab_glyph` font
//! support, so no font needs to be installed.

use std::error::Error;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::task::{Episode, Iteration, Task};

/// The pictures' size in pixels.
const SIZE: (u32, u32) = (1000, 560);
/// The font family every text uses.
const FONT: &str = "sans-serif";
const INK: RGBColor = RGBColor(25, 25, 30);
const GRID: RGBColor = RGBColor(225, 225, 230);
/// One colour per action leaf, in pre-order.
const LEAVES: [RGBColor; 3] = [RGBColor(31, 102, 220), RGBColor(46, 160, 67), RGBColor(240, 130, 20)];
const MEAN: RGBColor = RGBColor(31, 102, 220);
const ELITE: RGBColor = RGBColor(220, 60, 50);

/// Writes `reward.svg`, `reward.png`, `learning.svg` and `learning.png` into `dir`.
pub fn save(task: &Task, episode: &Episode, history: &[Iteration], dir: &Path) -> Result<(), Box<dyn Error>> {
    register_fonts()?;
    let file = |name: &str| dir.join(name);
    let (svg, png) = (file("reward.svg"), file("reward.png"));
    draw_reward(&SVGBackend::new(&svg, SIZE).into_drawing_area(), task, episode).map_err(|e| at(&svg, e))?;
    draw_reward(&BitMapBackend::new(&png, SIZE).into_drawing_area(), task, episode).map_err(|e| at(&png, e))?;
    let (svg, png) = (file("learning.svg"), file("learning.png"));
    draw_learning(&SVGBackend::new(&svg, SIZE).into_drawing_area(), history).map_err(|e| at(&svg, e))?;
    draw_learning(&BitMapBackend::new(&png, SIZE).into_drawing_area(), history).map_err(|e| at(&png, e))?;
    Ok(())
}

fn at(path: &Path, e: Box<dyn Error>) -> String {
    format!("{}: {e}", path.display())
}

type Area<DB> = DrawingArea<DB, Shift>;
type Drawn = Result<(), Box<dyn Error>>;

fn register_fonts() -> Result<(), Box<dyn Error>> {
    static FONTS: Once = Once::new();
    let mut result = Ok(());
    FONTS.call_once(|| {
        result = register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .and_then(|()| register_font(FONT, FontStyle::Bold, dejavu::sans::bold()))
            .map_err(|_| "the embedded font cannot be read".to_string());
    });
    Ok(result?)
}

fn title<DB: DrawingBackend>(root: &Area<DB>, text: &str) -> Result<Area<DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (head, body) = root.split_vertically(48);
    head.draw(&Text::new(text.to_string(), (24, 16), (FONT, 22).into_font().style(FontStyle::Bold).color(&INK)))?;
    Ok(body)
}

/// The reward at each step, the stretches of each active leaf shaded and named.
fn draw_reward<DB: DrawingBackend>(root: &Area<DB>, task: &Task, episode: &Episode) -> Drawn
where
    DB::ErrorType: 'static,
{
    let body = title(root, "Reward of a test episode: the robustness of the active leaf (paper Sec. 6.2)")?;
    let steps = &episode.steps;
    let n = steps.len() as f64;
    let lo = steps.iter().map(|s| s.reward).fold(0.0f64, f64::min);
    let hi = steps.iter().map(|s| s.reward).fold(0.0f64, f64::max);
    let pad = 0.12 * (hi - lo).max(0.1);
    let (y0, y1) = (lo - pad, hi + 2.5 * pad);
    let mut chart = ChartBuilder::on(&body)
        .margin(20)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.5..n - 0.5, y0..y1)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_desc("time step k")
        .y_desc("reward")
        .y_label_formatter(&|y| format!("{:.2}", if y.abs() < 5e-3 { 0.0 } else { *y }))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .label_style((FONT, 15).into_font().color(&INK))
        .axis_desc_style((FONT, 16).into_font().color(&INK))
        .draw()?;
    // The stretches of each active leaf.
    let mut start = 0;
    for k in 1..=steps.len() {
        if k < steps.len() && steps[k].active == steps[start].active {
            continue;
        }
        if let Some(leaf) = steps[start].active {
            let color = LEAVES[leaf % LEAVES.len()];
            let (a, b) = (start as f64 - 0.5, k as f64 - 0.5);
            chart.draw_series([Rectangle::new([(a, y0), (b, y1)], color.mix(0.13).filled())])?;
            let label = task.leaf_name(leaf).to_string();
            chart.draw_series([Text::new(
                label,
                (a + 0.3, y1 - 0.35 * pad),
                (FONT, 16).into_font().style(FontStyle::Bold).color(&color),
            )])?;
        }
        start = k;
    }
    chart.draw_series([PathElement::new(vec![(-0.5, 0.0), (n - 0.5, 0.0)], INK.mix(0.6).stroke_width(1))])?;
    let points: Vec<(f64, f64)> = steps.iter().enumerate().map(|(k, s)| (k as f64, s.reward)).collect();
    chart.draw_series(LineSeries::new(points.iter().copied(), INK.stroke_width(2)))?;
    chart.draw_series(points.iter().zip(steps).map(|(&(x, y), s)| {
        let color = s.active.map_or(INK, |l| LEAVES[l % LEAVES.len()]);
        Circle::new((x, y), 3, color.filled())
    }))?;
    let end = format!("{:?} at k = {}", episode.outcome, steps.len() - 1);
    let last = *points.last().expect("an episode has a step");
    chart.draw_series([Text::new(end, (last.0 - 3.2, last.1 + 0.9 * pad), (FONT, 15).into_font().color(&INK))])?;
    root.present()?;
    Ok(())
}

/// The mean and elite return of each iteration.
fn draw_learning<DB: DrawingBackend>(root: &Area<DB>, history: &[Iteration]) -> Drawn
where
    DB::ErrorType: 'static,
{
    let body = title(root, "Learning curve: cross-entropy method on the spec's reward")?;
    let n = history.len() as f64;
    let lo = history.iter().map(|i| i.mean.min(i.elite)).fold(0.0f64, f64::min);
    let hi = history.iter().map(|i| i.mean.max(i.elite)).fold(0.0f64, f64::max);
    let pad = 0.06 * (hi - lo).max(1.0);
    let mut chart = ChartBuilder::on(&body)
        .margin(20)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.5..n + 0.5, lo - pad..hi + pad)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_desc("iteration")
        .y_desc("return (sum of rewards of an episode)")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .label_style((FONT, 15).into_font().color(&INK))
        .axis_desc_style((FONT, 16).into_font().color(&INK))
        .draw()?;
    let series = |f: fn(&Iteration) -> f64| -> Vec<(f64, f64)> {
        history.iter().enumerate().map(|(i, it)| (i as f64 + 1.0, f(it))).collect()
    };
    for (name, color, points) in
        [("elite mean", ELITE, series(|i| i.elite)), ("population mean", MEAN, series(|i| i.mean))]
    {
        chart
            .draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(3)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3)));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(GRID)
        .label_font((FONT, 16).into_font().color(&INK))
        .draw()?;
    root.present()?;
    Ok(())
}
