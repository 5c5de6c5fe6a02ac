//! The commands that slice: `slice` writes the G-code, `layers` draws one
//! layer of it (or of any G-code file with layer markers).

use std::path::Path;

use super::flags::{LayersArgs, SliceArgs, SliceOpts};
use super::{Outcome, Progress, built, inputs, session, usage};
use crate::error::Error;
use crate::files;
use crate::mesh;
use crate::output::{Kind, guard};
use crate::pipeline::{Session, Stage};
use crate::render::preview;

use crate::slice::plan::{Head, PlannedLayer, Planning};

impl SliceOpts {
    /// The options as the library's overrides.
    fn overrides(&self) -> crate::slice::setup::Overrides {
        crate::slice::setup::Overrides {
            material: self.material.clone(),
            printer: self.printer.clone(),
            fabric_thickness: self.fabric_thickness,
            adhesion_height: self.adhesion_height,
            pause_at: self.pause_at.clone(),
            layer_height: self.layer_height,
            infill: self.infill,
            density: self.density,
            perimeters: self.perimeters,
            seam: self.seam,
            walls: self.walls,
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

/// What is sliced: a mesh read from a file, or a pattern's session (its
/// relief made there).
enum What {
    Mesh(mesh::Mesh),
    Pattern(Box<Session>),
}

/// A slice to make: what is sliced, and the settings, material and
/// printer it is made with.
struct Job {
    what: What,
    settings: crate::slice::Settings,
    material: crate::profile::Material,
    printer: crate::profile::Printer,
    /// The file sliced, as the G-code's title and errors name it.
    from: String,
    /// The mesh's lowest z, mm: the slicer starts there, so a mesh off
    /// the bed (below it or above it) is moved onto it.
    lowest: f64,
}

/// The job of slicing a pattern or mesh with the command-line options.
fn job(input: Option<&Path>, opts: &SliceOpts) -> Result<Job, Error> {
    let profiles = crate::profile::Profiles::discover()?;
    let setup = |print: Option<&crate::pattern::Print>, from: &str| {
        crate::slice::setup::setup(&profiles, print, &opts.overrides(), from)
    };
    let (what, su, from, lowest) = match input.filter(|p| mesh::io::kind_of(p).is_some()) {
        Some(p) => {
            let from = p.display().to_string();
            let read = mesh::io::read(p)?;
            let su = setup(None, &from)?;
            let mesh = sliceable(p, read, su.printer)?;
            let lowest = mesh.bbox().0.z;
            (What::Mesh(mesh), su, from, lowest)
        }
        None => {
            let mut s = session(input)?;
            built(&mut s)?;
            let from = s.file().to_string();
            let su = setup(Some(&s.pattern().print), &from)?;
            // the pieces against the bed before the relief is built
            s.located(|s| s.fits(su.printer))?;
            let lowest = s.located(Session::mesh)?.bbox().0.z;
            (What::Pattern(Box::new(s)), su, from, lowest)
        }
    };
    Ok(Job {
        what,
        settings: su.settings.clone(),
        material: su.material.clone(),
        printer: su.printer.clone(),
        from,
        lowest,
    })
}

impl What {
    /// The plan's first stages ([`crate::slice::plan::start`]); a
    /// setting's problem is located in the pattern, or named with the
    /// mesh file `from`. Only the plan's own copy of the layers is kept:
    /// the mesh (a file's, taken out of the job) and the session's relief
    /// go, their memory to the batches.
    fn start<'a>(
        &mut self,
        s: &'a crate::slice::Settings,
        m: &'a crate::profile::Material,
        p: &'a crate::profile::Printer,
        from: &str,
    ) -> Result<(Head, Planning<'a>), Error> {
        match self {
            What::Pattern(session) => {
                let started = session.located(|x| x.start_plan(s, m, p));
                session.invalidate(Stage::Relief);
                started
            }
            What::Mesh(mesh) => {
                let mesh = std::mem::take(mesh);
                crate::slice::plan::start(&mesh, &[], s, m, p).map_err(|e| {
                    e.flag_error().unwrap_or_else(|| {
                        usage(from, e.message.clone(), e.help.as_deref().unwrap_or(""))
                    })
                })
            }
        }
    }
}

impl Job {
    /// The whole plan, held.
    fn plan(mut self) -> Result<crate::slice::plan::Plan, Error> {
        let (head, mut planning) =
            self.what
                .start(&self.settings, &self.material, &self.printer, &self.from)?;
        let bar = Progress::new("slicing", 20);
        let tick = |k: usize, n: usize| bar.tick(k, n);
        let mut layers = Vec::with_capacity(head.layers);
        while let Some(batch) = planning.next_batch(&tick) {
            layers.extend(batch);
        }
        bar.done();
        Ok(head.into_plan(layers))
    }

    /// The G-code written to `output` as the layers are planned, a batch
    /// at a time (to a file beside it, renamed over it once whole; `-` for
    /// standard output, through a file in the temporary folder): neither
    /// the plan nor its text is ever held whole. `each` is given every
    /// batch once it is written.
    fn write_gcode(
        &mut self,
        output: &Path,
        mut each: impl FnMut(&[PlannedLayer]) + Send,
    ) -> Result<(Head, crate::slice::gcode::Output), Error> {
        use crate::slice::gcode::{Failure, Stream};
        let (head, mut planning) =
            self.what
                .start(&self.settings, &self.material, &self.printer, &self.from)?;
        let bar = Progress::new("slicing", 20);
        let tick = |k: usize, n: usize| bar.tick(k, n);
        let stream = |f: &mut std::fs::File| -> Result<crate::slice::gcode::Output, Failure> {
            let sink = std::io::BufWriter::with_capacity(1 << 20, files::Writeback::new(f));
            let mut st = Stream::start(
                head.frame(),
                &self.settings,
                &self.material,
                &self.printer,
                &self.from,
                sink,
            )?;
            st.planned(&mut planning, &tick, false, |b: &[PlannedLayer]| {
                each(b);
                true
            })?;
            let (o, sink) = st.finish()?;
            sink.into_inner().map_err(|e| Failure::Io(e.into_error()))?;
            Ok(o)
        };
        let failed = |e: Failure, at: &Path| match e {
            Failure::Io(source) => Error::Write {
                path: at.to_path_buf(),
                source,
            },
            Failure::Problem(e) => usage(
                &self.from,
                e.message.clone(),
                e.help.as_deref().unwrap_or(""),
            ),
            // (the command line never asks the writing to stop)
            Failure::Stopped => Error::Write {
                path: at.to_path_buf(),
                source: std::io::Error::other("stopped"),
            },
        };
        let result = if output == Path::new("-") {
            // (the file is removed when `tmp` goes)
            let tmp = files::Scratch::new("gcode");
            (|| {
                let o = files::write_with(tmp.path(), stream).map_err(|e| failed(e, output))?;
                let mut f = std::fs::File::open(tmp.path())
                    .map_err(|e| failed(Failure::Io(e), tmp.path()))?;
                std::io::copy(&mut f, &mut std::io::stdout().lock())
                    .map_err(|e| failed(Failure::Io(e), output))?;
                Ok(o)
            })()
        } else {
            files::write_atomic_with(output, stream).map_err(|e| failed(e, output))
        };
        bar.done();
        Ok((head, result?))
    }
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
        send,
    } = a;
    // a stamp that cannot be read is told before the slice, as the
    // setting it is
    crate::slice::gcode::made_at().map_err(|e| {
        usage(
            "SOURCE_DATE_EPOCH",
            e.to_string(),
            "unset it for the clock's time, or set it to whole seconds since 1970 (`date +%s`)",
        )
    })?;
    if send.upload.is_some() && output == Path::new("-") {
        return Err(usage(
            "--upload",
            "--upload sends a file, and -o - writes to standard output".into(),
            "write a file with -o FILE.gcode and upload that",
        ));
    }
    // the host and its key before the slice, so that a wrong name or an
    // unreadable key is told at once
    let host = match &send.upload {
        Some(name) => Some(super::host::named(name, "--upload")?),
        None => None,
    };
    guard(&output, &inputs(&input), Kind::Gcode, force)?;
    let mut job = job(input.as_deref(), &opts)?;
    let lowest = job.lowest;
    // each layer's area left out, and, for the report, the layers
    let mut left: Vec<f64> = Vec::new();
    let mut tally = crate::slice::report::Tally::default();
    let (head, o) = job.write_gcode(&output, |batch| {
        left.extend(batch.iter().map(|l| l.left_out));
        if report {
            tally.add(batch);
        }
    })?;
    let mut out = format!(
        "wrote {}: {} layers, {} pause(s), {} on {}, estimated {}, {:.2} m of filament ({:.1} g)\n",
        output.display(),
        o.layers,
        o.pauses.len(),
        job.material.name,
        job.printer.name,
        crate::slice::gcode::duration(o.time),
        o.filament / 1000.0,
        o.mass
    );
    if lowest.abs() > crate::geom::tol::NO_LENGTH_MM {
        out.push_str(&format!(
            "note: the mesh's lowest point is at z = {:.3} mm; it is printed from the bed up, moved {} by {:.3} mm\n",
            lowest,
            if lowest < 0.0 { "up" } else { "down" },
            lowest.abs()
        ));
    }
    let total: f64 = left.iter().sum();
    if total > 0.0 {
        out.push_str(&left_out_note(
            &left,
            job.settings.min_width,
            input.as_deref(),
            total,
        ));
    }
    if report {
        out.push_str(&crate::slice::report::table(
            &tally,
            &head.pauses,
            &head.resolution,
            &job.material,
        ));
    }
    if output == Path::new("-") {
        // the G-code went to standard output: the summary must not
        // follow it there, where a host would send it to the printer
        eprint!("{out}");
        return Ok(Outcome::text(String::new()));
    }
    if let Some(h) = host {
        // the slice's summary first: the file is written whatever the
        // host does
        Outcome::text(out).print();
        return Ok(Outcome::text(super::host::send(&h, &output, send.start)?));
    }
    Ok(Outcome::text(out))
}

/// What the slicer left out as too thin for a bead, where the most of it
/// is, and where to see it. `check` measures the design against the print
/// limits, not the beads, so it does not list these slivers.
fn left_out_note(layers: &[f64], min_width: f64, input: Option<&Path>, left: f64) -> String {
    let (most, at) = layers
        .iter()
        .enumerate()
        .map(|(i, &l)| (l, i))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
    let file = input.map_or(String::new(), |p| format!(" {}", p.display()));
    let me = super::show::invocation();
    format!(
        "left out: {left:.2} mm² over all layers, slivers thinner than the narrowest bead ({} mm); the most on layer {} of {} ({most:.2} mm²)\n  \
         `--report` lists them layer by layer; `{me} layers{file} --layer {}` draws that layer\n  \
         (`{me} check` does not list them: it measures the design against the print limits, not the beads the slicer lays)\n",
        min_width,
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
            let job = job(input.as_deref(), &opts)?;
            let width = job.settings.width;
            (job.plan()?.toolpaths(), Some(width))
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
        Some(w) => preview::render_beads(&l.paths, &l.widths, None, w, view, o),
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
