//! A line chart with labelled horizontal limit lines (e.g. EN 1991-2's deck-acceleration
//! limits), written as PNG and SVG like every figure (see `plot`).

use crate::report::plot::{
    axes, mesh, range, save, segments, stroke, Figure, Legend, PlotError, Segments, Series,
    COLOURS, FONT,
};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Curves (one colour and line style each, in a legend) and horizontal limit lines, each
/// drawn dashed in black across the chart with its label above it at the left.
pub struct LimitPlot<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    /// (value, label) of each horizontal line, in the vertical axis' unit
    pub limits: Vec<(f64, String)>,
}

impl LimitPlot<'_> {
    /// Draw `<stem>.png` and `<stem>.svg`: the vertical range spans 0, the data and every
    /// limit, raised at the top so that the legend (upper right) covers no curve or line.
    pub fn write(&self, stem: &Path) -> Result<(), PlotError> {
        let fail = |m: String| PlotError::Draw(format!("{}: {m}", stem.display()));
        let mut curves = Vec::with_capacity(self.series.len());
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(fail(format!("series {:?}: lengths differ", s.label)));
            }
            curves.push(segments(s.x.iter().copied().zip(s.y.iter().copied())));
        }
        let pts = || curves.iter().flatten().flatten().copied();
        let x = range(pts().map(|p| p.0)).ok_or_else(|| fail("no finite data".into()))?;
        let ys = pts()
            .map(|p| p.1)
            .chain(self.limits.iter().map(|l| l.0))
            .chain([0.0]);
        let mut y = range(ys).ok_or_else(|| fail("no finite data".into()))?;
        // the legend box as LinePlot's, with more clearance for the limit labels
        let legend = Legend {
            chars: self
                .series
                .iter()
                .map(|s| s.label.chars().count())
                .max()
                .unwrap_or(0),
            rows: self.series.len(),
            pad: 0.08,
            max_height: 0.8,
        };
        let limits = self.limits.iter().map(|l| l.0);
        y = legend.clear(x, y, |x_left| {
            pts()
                .filter(move |p| p.0 >= x_left)
                .map(|p| p.1)
                .chain(limits)
        });
        save(
            stem,
            &Limits {
                plot: self,
                curves,
                x,
                y,
            },
        )
    }
}

struct Limits<'p, 'a> {
    plot: &'p LimitPlot<'a>,
    curves: Vec<Segments>,
    x: (f64, f64),
    y: (f64, f64),
}

impl Figure for Limits<'_, '_> {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        let p = self.plot;
        let err = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = axes(&root, p.title, self.x, self.y, 40)?;
        mesh(&mut chart, (p.x_label, p.y_label), self.x, self.y, true)?;
        let black = BLACK.stroke_width(2);
        for (v, _) in &p.limits {
            let line = vec![(self.x.0, *v), (self.x.1, *v)];
            chart
                .draw_series(std::iter::once(DashedPathElement::new(line, 10, 6, black)))
                .map_err(|e| err(&e))?;
        }
        for (k, segs) in self.curves.iter().enumerate() {
            let style = COLOURS[k % COLOURS.len()].stroke_width(3);
            let anno = chart
                .draw_series(segs.iter().map(|s| stroke(s.clone(), k, style)))
                .map_err(|e| err(&e))?;
            if !p.series[k].label.is_empty() {
                anno.label(p.series[k].label)
                    .legend(move |(x, y)| stroke(vec![(x, y), (x + 44, y)], k, style));
            }
        }
        // the labels over the curves; the lowest line's under it, the others' above, so
        // that close lines stay legible
        let x_text = self.x.0 + 0.01 * (self.x.1 - self.x.0);
        let lift = 0.005 * (self.y.1 - self.y.0);
        let lowest = p.limits.iter().map(|l| l.0).fold(f64::INFINITY, f64::min);
        for (v, label) in &p.limits {
            let (pos, y) = if *v == lowest && p.limits.len() > 1 {
                (VPos::Top, v - lift)
            } else {
                (VPos::Bottom, v + lift)
            };
            let text = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Left, pos));
            chart
                .draw_series(std::iter::once(Text::new(label.clone(), (x_text, y), text)))
                .map_err(|e| err(&e))?;
        }
        if p.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .margin(12)
                .legend_area_size(52)
                .label_font((FONT, 22))
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_curves_and_limits_to_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("vbi-plot-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let x = [40.0, 100.0, 160.0];
        let (a, b) = ([0.5, 2.0, 1.0], [1.0, 6.0, 0.2]);
        let plot = LimitPlot {
            title: "t",
            x_label: "speed (km/h)",
            y_label: "a (m/s2)",
            series: vec![
                Series {
                    label: "one",
                    x: &x,
                    y: &a,
                },
                Series {
                    label: "two",
                    x: &x,
                    y: &b,
                },
            ],
            limits: vec![(3.5, "3.5 m/s2".into()), (5.0, "5 m/s2".into())],
        };
        plot.write(&dir.join("f")).unwrap();
        let svg = std::fs::read_to_string(dir.join("f.svg")).unwrap();
        assert!(svg.contains("3.5 m/s2") && svg.contains("5 m/s2") && svg.contains("two"));
        assert!(std::fs::metadata(dir.join("f.png")).unwrap().len() > 1000);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
