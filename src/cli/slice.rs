//! The commands that slice: `slice` writes the G-code, `layers` draws one
//! layer of it (or of any G-code file with layer markers).

use std::path::Path;

use super::flags::{InfillArg, LayersArgs, SeamArg, SliceArgs, SliceOpts, WallsArg};
use super::{Outcome, Progress, inputs, loaded, usage};
use crate::design::build;
use crate::error::Error;
use crate::files;
use crate::output::{Kind, guard};
use crate::render::preview;
use crate::{mesh, pipeline};

/// What `slice` and `layers` make: the plan, its G-code and the names of
/// the material and printer used.
struct Sliced {
    plan: crate::slice::plan::Plan,
    output: crate::slice::gcode::Output,
    settings: crate::slice::Settings,
    material: crate::profile::Material,
    printer: String,
    /// The mesh's lowest z, mm: the slicer starts there, so a mesh off
    /// the bed (below it or above it) is moved onto it.
    lowest: f64,
}

impl SliceOpts {
    /// The options as the library's overrides.
    fn overrides(&self) -> crate::slice::setup::Overrides {
        use crate::slice;
        crate::slice::setup::Overrides {
            material: self.material.clone(),
            printer: self.printer.clone(),
            fabric_thickness: self.fabric_thickness,
            adhesion_height: self.adhesion_height,
            pause_at: self.pause_at.clone(),
            layer_height: self.layer_height,
            infill: self.infill.map(|i| match i {
                InfillArg::Rectilinear => slice::Infill::Rectilinear,
                InfillArg::Grid => slice::Infill::Grid,
                InfillArg::Triangles => slice::Infill::Triangles,
            }),
            density: self.density,
            perimeters: self.perimeters,
            seam: self.seam.map(|x| match x {
                SeamArg::Aligned => slice::Seam::Aligned,
                SeamArg::Nearest => slice::Seam::Nearest,
                SeamArg::Rear => slice::Seam::Rear,
            }),
            walls: self.walls.map(|w| match w {
                WallsArg::Variable => slice::Walls::Variable,
                WallsArg::Classic => slice::Walls::Classic,
            }),
            relative_e: match (self.relative_e, self.absolute_e) {
                (true, _) => Some(true),
                (_, true) => Some(false),
                _ => None,
            },
            arcs: match (self.arcs, self.no_arcs) {
                (true, _) => Some(true),
                (_, true) => Some(false),
                _ => None,
            },
        }
    }
}

/// Slice a pattern or mesh with the command-line options.
fn run_slice(input: Option<&Path>, opts: &SliceOpts) -> Result<Sliced, Error> {
    let profiles = crate::profile::Profiles::discover()?;
    let setup = |print: Option<&crate::pattern::Print>, from: &str| {
        crate::slice::setup::setup(&profiles, print, &opts.overrides(), from)
    };
    let bar = Progress::new("slicing", 20);
    let tick = |k: usize, n: usize| bar.tick(k, n);
    let (m, from, su, plan) = match input.filter(|p| mesh::io::kind_of(p).is_some()) {
        Some(p) => {
            let from = p.display().to_string();
            let read = mesh::io::read(p)?;
            let su = setup(None, &from)?;
            let m = sliceable(p, read, su.printer)?;
            let plan = crate::slice::plan::plan(&m, &su.settings, su.material, su.printer, &tick)
                .map_err(|e| {
                    e.flag_error().unwrap_or_else(|| {
                        usage(&from, e.message.clone(), e.help.as_deref().unwrap_or(""))
                    })
                });
            (m, from, su, plan)
        }
        None => {
            let l = loaded(input)?;
            let b = build(&l)?;
            let m = pipeline::mesh(&l, &b)?;
            let su = setup(Some(&l.pattern.print), &l.source.file)?;
            // a slicer setting's problem is located in the pattern
            // each tile an object the host may skip, where the printer
            // labels objects
            let tiles = b.layout.tile_polygons();
            let plan = crate::slice::plan::plan_labelled(
                &m,
                &tiles,
                &su.settings,
                su.material,
                su.printer,
                &tick,
            )
            .map_err(|e| l.source.error(&[e], Some(&l.pattern)));
            (m, l.source.file.clone(), su, plan)
        }
    };
    bar.done();
    let plan = plan?;
    let output = crate::slice::gcode::write(&plan, &su.settings, su.material, su.printer, &from)
        .map_err(|e| usage(&from, e.message.clone(), e.help.as_deref().unwrap_or("")))?;
    Ok(Sliced {
        lowest: m.bbox().0.z,
        plan,
        output,
        settings: su.settings.clone(),
        material: su.material.clone(),
        printer: su.printer.name.clone(),
    })
}

/// A mesh read from `p`, repaired, if it can be sliced on `printer`: one
/// larger than the bed is refused as read, before the repairs; slicing
/// needs every section closed, not a 2-manifold, so bodies that touch (a
/// shared face or edge) slice.
fn sliceable(
    p: &Path,
    read: mesh::Mesh,
    printer: &crate::profile::Printer,
) -> Result<mesh::Mesh, Error> {
    let (lo, hi) = read.bbox();
    if let Some(why) = printer.bed_misfit((hi - lo).truncate()) {
        return Err(usage(
            &p.display().to_string(),
            why,
            "scale the mesh down, or a printer with a larger bed (--printer)",
        ));
    }
    let (m, imp) = mesh::io::import_read(read);
    if imp.repaired.closed {
        return Ok(m);
    }
    let at = imp.repaired.open_at.map_or(String::new(), |c| {
        format!(
            "; the first open edge is near ({:.2}, {:.2}, {:.2})",
            c[0], c[1], c[2]
        )
    });
    Err(Error::BadMesh {
        path: p.to_path_buf(),
        message: format!(
            "cannot be sliced: {} (after repairs: {}){at}",
            imp.repaired, imp.repairs
        ),
        help: Some(if imp.repaired.open_edges > 0 {
            "the surface has holes: close them in a mesh editor, or export the mesh watertight"
                .into()
        } else if imp.repaired.inside_out {
            "the faces point inward: flip the normals in a mesh editor".into()
        } else {
            "some faces run the wrong way round: recompute the normals in a mesh editor".into()
        }),
    })
}

/// `tessera slice`.
pub fn slice(a: SliceArgs) -> Result<Outcome, Error> {
    let SliceArgs {
        input,
        opts,
        output,
        force,
        report,
    } = a;
    guard(&output, &inputs(&input), Kind::Gcode, force)?;
    let sl = run_slice(input.as_deref(), &opts)?;
    let o = &sl.output;
    super::write_out_parts(&output, &o.bytes())?;
    let mut out = format!(
        "wrote {}: {} layers, {} pause(s), {} on {}, estimated {}, {:.2} m of filament ({:.1} g)\n",
        output.display(),
        o.layers,
        o.pauses.len(),
        sl.material.name,
        sl.printer,
        crate::slice::gcode::duration(o.time),
        o.filament / 1000.0,
        o.mass
    );
    if sl.lowest.abs() > 1e-6 {
        out.push_str(&format!(
            "note: the mesh's lowest point is at z = {:.3} mm; it is printed from the bed up, moved {} by {:.3} mm\n",
            sl.lowest,
            if sl.lowest < 0.0 { "up" } else { "down" },
            sl.lowest.abs()
        ));
    }
    let left = sl.plan.left_out();
    if left > 0.0 {
        out.push_str(&left_out_note(&sl, input.as_deref(), left));
    }
    if report {
        out.push_str(&crate::slice::report::table(&sl.plan, &sl.material));
    }
    Ok(Outcome::text(out))
}

/// What the slicer left out as too thin for a bead, where the most of it
/// is, and where to see it. `check` measures the design against the print
/// limits, not the beads, so it does not list these slivers.
fn left_out_note(sl: &Sliced, input: Option<&Path>, left: f64) -> String {
    let layers = &sl.plan.layers;
    let (most, at) = layers
        .iter()
        .enumerate()
        .map(|(i, l)| (l.left_out, i))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
    let file = input.map_or(String::new(), |p| format!(" {}", p.display()));
    let me = super::show::invocation();
    format!(
        "left out: {left:.2} mm² over all layers, slivers thinner than the narrowest bead ({} mm); the most on layer {} of {} ({most:.2} mm²)\n  \
         `--report` lists them layer by layer; `{me} layers{file} --layer {}` draws that layer\n  \
         (`{me} check` does not list them: it measures the design against the print limits, not the beads the slicer lays)\n",
        sl.settings.min_width,
        at + 1,
        layers.len(),
        at + 1
    )
}

/// `tessera layers`.
pub fn layers(a: LayersArgs) -> Result<Outcome, Error> {
    let LayersArgs {
        input,
        layer,
        raster,
        opts,
    } = a;
    let mut out = String::new();
    // G-code from anywhere is read back; a pattern or mesh is
    // sliced and its plan drawn
    let (t, nominal) = match input.as_deref().filter(|p| {
        p.extension()
            .is_some_and(|e| e == "gcode" || e == "gco" || e == "g")
    }) {
        Some(p) => {
            let text = files::read_text(p)?;
            (crate::slice::read::read(&text), None)
        }
        None => {
            let sl = run_slice(input.as_deref(), &opts)?;
            (sl.plan.toolpaths(), Some(sl.settings.width))
        }
    };
    if t.layers.is_empty() {
        let file = input
            .as_deref()
            .map_or("layers".into(), |p| p.display().to_string());
        return Err(usage(
            &file,
            "no ;LAYER: comments in this G-code".into(),
            "tessera reads G-code with ;LAYER:n markers (tessera's, Cura's, PrusaSlicer's with labels)",
        ));
    }
    // screens number layers from 1; the G-code's own ;LAYER: from 0
    let n = match layer {
        Some(k) if k == 0 || k > t.layers.len() => {
            return Err(usage(
                &format!("--layer {k}"),
                format!(
                    "there is no layer {k}: layers are numbered 1 to {}",
                    t.layers.len()
                ),
                &format!(
                    "--layer 1 to {} (layer k is the G-code's ;LAYER:k-1)",
                    t.layers.len()
                ),
            ));
        }
        Some(k) => k - 1,
        None => t
            .pauses_after
            .first()
            .map_or(0, |p| (p + 1).min(t.layers.len() - 1)),
    };
    let l = &t.layers[n];
    let view = t.frame();
    let o = raster.options(2);
    let drawn = match nominal {
        Some(w) => preview::render_beads(&l.paths, &l.widths, w, view, o),
        None => preview::render_paths(&l.paths, view, &[], o),
    };
    for line in drawn {
        out.push_str(&line);
        out.push('\n');
    }
    let pause = if t.pauses_after.contains(&n) {
        " · the print pauses after this layer (lay the fabric)"
    } else if n > 0 && t.pauses_after.contains(&(n - 1)) {
        " · first layer on the fabric"
    } else {
        ""
    };
    out.push_str(&format!(
        "layer {} of {} (;LAYER:{n}) · z {:.2} mm · {} paths, {:.0} mm extruded{pause}\n",
        n + 1,
        t.layers.len(),
        l.z,
        l.paths.len(),
        l.extruded
    ));
    Ok(Outcome::text(out))
}
