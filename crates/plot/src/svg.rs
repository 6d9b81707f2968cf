//! Finishing plotters' SVG document: every `<image>` element its backend wrote for a raster
//! ([`crate::raster`]) is rewritten to cover its recorded canvas rectangle (`preserveAspectRatio="none"`,
//! no smoothing between cells: `image-rendering` pixelated), with a `data:image/png;base64,` URI as
//! `xlink:href` (the backend writes the media type `png` alone, which viewers need not accept), and
//! the root element declares the xlink namespace. Everything else (paths, polygons, `<text>` in the
//! embedded font's family) is the backend's.
//!
//! Tested by: `crates/plot/tests/svg.rs` (`a_heat_map_is_one_image_with_vector_axes`).

use crate::error::PlotError;
use crate::raster::Placement;

const SVG_NS: &str = "xmlns=\"http://www.w3.org/2000/svg\"";
const XLINK_NS: &str = "xmlns:xlink=\"http://www.w3.org/1999/xlink\"";

/// The document `svg` with its images at `placements` (one per `<image>`, in order).
pub(crate) fn finish(svg: &str, placements: &[Placement]) -> Result<String, PlotError> {
    let mut out = String::with_capacity(svg.len() + 200 * placements.len() + 64);
    let mut rest = svg;
    let mut found = 0;
    while let Some(start) = rest.find("<image ") {
        let end = rest[start..]
            .find("/>")
            .map(|e| start + e + 2)
            .ok_or(PlotError::SvgImages {
                found,
                drawn: placements.len(),
            })?;
        let tag = &rest[start..end];
        let href = tag
            .split_once("href=\"")
            .and_then(|(_, v)| v.split_once('"'))
            .map(|(v, _)| v)
            .unwrap_or_default();
        let data = href
            .strip_prefix("data:png;base64,")
            .or_else(|| href.strip_prefix("data:image/png;base64,"))
            .unwrap_or(href);
        let p = placements.get(found).ok_or(PlotError::SvgImages {
            found: found + 1,
            drawn: placements.len(),
        })?;
        out.push_str(&rest[..start]);
        out.push_str(&format!(
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
             image-rendering=\"optimizeSpeed\" style=\"image-rendering:pixelated\" \
             xlink:href=\"data:image/png;base64,{data}\"/>",
            p.x, p.y, p.w, p.h
        ));
        rest = &rest[end..];
        found += 1;
    }
    out.push_str(rest);
    if found != placements.len() {
        return Err(PlotError::SvgImages {
            found,
            drawn: placements.len(),
        });
    }
    Ok(out.replacen(SVG_NS, &format!("{SVG_NS} {XLINK_NS}"), 1))
}
