//! The pictures of a synthesized run (as the paper's Fig. 7): the grid, its
//! walls, the cells of the start, A, B and the charger, the robot's path
//! coloured by the task it is on, and the times at which nodes decide.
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
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};
use tbt::{NodeId, NodeKind};

use crate::world::{Grid, Mission, Trip};

/// The picture's size in pixels.
const SIZE: (u32, u32) = (1060, 714);

/// The font family every text uses.
const FONT: &str = "sans-serif";

const START: RGBColor = RGBColor(46, 160, 67);
const CHARGER: RGBColor = RGBColor(200, 40, 170);
const GOAL_A: RGBColor = RGBColor(31, 102, 220);
const GOAL_B: RGBColor = RGBColor(240, 130, 20);
const WALL: RGBColor = RGBColor(70, 70, 78);
const LINES: RGBColor = RGBColor(200, 200, 205);
const INK: RGBColor = RGBColor(25, 25, 30);

/// A run to draw.
pub struct Picture<'a> {
    /// The world.
    pub grid: &'a Grid,
    /// The spec (for the names of its nodes).
    pub mission: &'a Mission,
    /// The run.
    pub trip: &'a Trip,
    /// The headline.
    pub title: String,
    /// The line under it.
    pub subtitle: String,
}

/// Draws `picture` into `svg` and `png`.
pub fn save(picture: &Picture<'_>, svg: &Path, png: &Path) -> Result<(), Box<dyn Error>> {
    register_fonts()?;
    draw(&SVGBackend::new(svg, SIZE).into_drawing_area(), picture).map_err(|e| format!("{}: {e}", svg.display()))?;
    draw(&BitMapBackend::new(png, SIZE).into_drawing_area(), picture).map_err(|e| format!("{}: {e}", png.display()))?;
    Ok(())
}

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

/// The colour of the path while `action` runs: that of its target, by the
/// order of the actions in the tree (A, the charger, B in the spec).
fn task_color(picture: &Picture<'_>, action: Option<NodeId>) -> RGBColor {
    let tree = picture.mission.tree();
    let actions: Vec<NodeId> = tree.ids().filter(|id| matches!(tree.node(*id).kind(), NodeKind::Action(_))).collect();
    match action.and_then(|a| actions.iter().position(|b| *b == a)) {
        Some(0) => GOAL_A,
        Some(1) => CHARGER,
        Some(2) => GOAL_B,
        _ => INK,
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, picture: &Picture<'_>) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(70);
    title.draw(&Text::new(
        picture.title.clone(),
        (24, 14),
        (FONT, 24).into_font().style(FontStyle::Bold).color(&INK),
    ))?;
    title.draw(&Text::new(picture.subtitle.clone(), (24, 46), (FONT, 16).into_font().color(&INK)))?;
    let (left, right) = body.split_horizontally(640);
    draw_grid(&left, picture)?;
    draw_panel(&right, picture)?;
    root.present()?;
    Ok(())
}

fn draw_grid<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, picture: &Picture<'_>) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let grid = picture.grid;
    let (w, h) = (f64::from(grid.width), f64::from(grid.height));
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(32)
        .y_label_area_size(32)
        .build_cartesian_2d(-0.5..w - 0.5, -0.5..h - 0.5)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(grid.width as usize)
        .y_labels(grid.height as usize)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .label_style((FONT, 14).into_font().color(&INK))
        .x_desc("x")
        .y_desc("y")
        .axis_desc_style((FONT, 14).into_font().color(&INK))
        .draw()?;

    // The cells: free, wall, or one of the four named cells.
    let named = [
        (grid.start, START, "start"),
        (grid.charger, CHARGER, "charger"),
        (grid.a, GOAL_A, "A"),
        (grid.b, GOAL_B, "B"),
    ];
    for x in 0..grid.width {
        for y in 0..grid.height {
            let (fx, fy) = (f64::from(x), f64::from(y));
            let corners = [(fx - 0.5, fy - 0.5), (fx + 0.5, fy + 0.5)];
            let fill: ShapeStyle = match named.iter().find(|(c, _, _)| *c == (x, y)) {
                Some((_, color, _)) => color.mix(0.28).filled(),
                None if grid.walls.contains(&(x, y)) => WALL.filled(),
                None => WHITE.filled(),
            };
            chart.draw_series([Rectangle::new(corners, fill), Rectangle::new(corners, LINES.stroke_width(1))])?;
        }
    }
    for ((x, y), color, name) in named {
        // A letter in the top left corner, a word along the bottom.
        let (size, dy, anchor) = if name.len() > 1 { (12, -0.44, VPos::Bottom) } else { (17, 0.44, VPos::Top) };
        let style = (FONT, size).into_font().style(FontStyle::Bold).color(&color).pos(Pos::new(HPos::Left, anchor));
        chart.draw_series([Text::new(name, (f64::from(x) - 0.44, f64::from(y) + dy), style)])?;
    }

    // The path, one segment per move, coloured by the task the robot is on;
    // the segments of different tasks are shifted a little so that a cell
    // passed twice shows both passes.
    let tree = picture.mission.tree();
    let actions: Vec<NodeId> = tree.ids().filter(|id| matches!(tree.node(*id).kind(), NodeKind::Action(_))).collect();
    let shift = |action: Option<NodeId>| match action.and_then(|a| actions.iter().position(|b| *b == a)) {
        Some(i) => [0.0, 0.12, -0.12][i % 3],
        None => 0.0,
    };
    let steps = &picture.trip.steps;
    // A move starts where the previous one ended (with its shift), so the
    // path is one line.
    let mut before = 0.0;
    for (i, pair) in steps.windows(2).enumerate() {
        let action = picture.trip.replay.running.get(i).copied().flatten();
        let (d, color) = (shift(action), task_color(picture, action));
        let [(_, from), (_, to)] = pair else { continue };
        let end = (f64::from(to.x) + d, f64::from(to.y) + d);
        let points = vec![(f64::from(from.x) + before, f64::from(from.y) + before), end];
        chart.draw_series([PathElement::new(points, color.stroke_width(4))])?;
        chart.draw_series([Circle::new(end, 3, color.filled())])?;
        before = d;
    }
    if let Some((_, first)) = steps.first() {
        chart.draw_series([Circle::new((f64::from(first.x), f64::from(first.y)), 6, START.filled())])?;
    }

    // Where and when nodes decide: a ring around the cell and the time, on
    // white, above and right of the ring.
    for (k, (t, robot)) in steps.iter().enumerate() {
        if picture.trip.changes_at(tree, k, true).is_empty() {
            continue;
        }
        let (x, y) = (f64::from(robot.x), f64::from(robot.y));
        chart.draw_series([Circle::new((x, y), 16, INK.stroke_width(2))])?;
        let label = format!("t = {t}");
        let style = (FONT, 15).into_font().style(FontStyle::Bold).color(&INK);
        let (w, h) = area.estimate_text_size(&label, &style)?;
        let (w, h) = (w as i32 + 8, h as i32 + 6);
        let tag = EmptyElement::at((x + 0.22, y + 0.28))
            + Rectangle::new([(0, -h), (w, 0)], WHITE.filled())
            + Rectangle::new([(0, -h), (w, 0)], INK.stroke_width(1))
            + Text::new(label, (4, 3 - h), style);
        chart.draw_series([tag])?;
    }
    Ok(())
}

/// Lines of text down a drawing area.
struct Lines<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    /// The top of the next line, in pixels.
    y: i32,
}

impl<DB: DrawingBackend> Lines<'_, DB>
where
    DB::ErrorType: 'static,
{
    /// Writes `text` at `x` and moves down by `gap`.
    fn write(&mut self, x: i32, text: &str, style: &TextStyle<'_>, gap: i32) -> Result<(), Box<dyn Error>> {
        self.area.draw(&Text::new(text.to_string(), (x, self.y), style.clone()))?;
        self.y += gap;
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, picture: &Picture<'_>) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let heading = (FONT, 17).into_font().style(FontStyle::Bold).color(&INK);
    let body = (FONT, 15).into_font().color(&INK);
    let mut lines = Lines { area, y: 24 };

    lines.write(8, "The robot's tasks", &heading, 28)?;
    let tree = picture.mission.tree();
    let actions: Vec<NodeId> = tree.ids().filter(|id| matches!(tree.node(*id).kind(), NodeKind::Action(_))).collect();
    for action in &actions {
        let color = task_color(picture, Some(*action));
        let label = crate::world::node_name(tree, *action);
        let formula = match tree.node(*action).kind() {
            NodeKind::Action(f) => f.to_string(),
            _ => String::new(),
        };
        let ran = picture.trip.decisions.iter().any(|e| e.node == *action);
        let note = if ran { "" } else { "   (not run)" };
        area.draw(&PathElement::new(vec![(10, lines.y + 9), (34, lines.y + 9)], color.stroke_width(4)))?;
        lines.write(44, &format!("{label}: {formula}{note}"), &body.clone().color(&color), 24)?;
    }

    lines.y += 12;
    lines.write(8, "Decisions (time, cell, battery; node)", &heading, 28)?;
    for (k, (t, robot)) in picture.trip.steps.iter().enumerate() {
        let decided = picture.trip.changes_at(tree, k, true);
        if decided.is_empty() {
            continue;
        }
        lines.write(8, &format!("t = {t}   ({}, {})   {} %", robot.x, robot.y, robot.battery), &heading, 22)?;
        for d in decided {
            lines.write(28, &d, &body, 22)?;
        }
    }
    Ok(())
}
