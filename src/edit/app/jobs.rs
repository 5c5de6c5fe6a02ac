//! The work off the key path: the checks on a worker thread that always
//! takes the newest design, and slicing on a thread of its own.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use super::{App, CHECK_DELAY, Checked, Running, SliceMsg, Sliced};
use crate::check::{self, Report};
use crate::design::Built;
use crate::error::Problem;
use crate::geom::poly::BBox;
use crate::pipeline::Session;
use crate::profile::Profiles;
use crate::slice::gcode::{Failure, Stream};
use crate::slice::read::Toolpaths;

pub(super) struct CheckJob {
    generation: u64,
    session: Session,
    built: Arc<Built>,
    /// Measure the design's metrics too (the relief is built for them).
    measure: bool,
}

/// What the worker found for a design generation: its check, its metrics
/// when they were asked for, and the session they were made in (with the
/// relief the metrics built).
type Done = (
    u64,
    Result<Report, Problem>,
    Option<Result<crate::measure::metrics::Metrics, crate::error::Problem>>,
    Session,
);

/// The check worker: one thread, always the newest job.
pub(super) struct Worker {
    jobs: mpsc::Sender<CheckJob>,
    done: mpsc::Receiver<Done>,
}

impl Worker {
    pub(super) fn start() -> Worker {
        let (jobs, rx) = mpsc::channel::<CheckJob>();
        let (tx, done) = mpsc::channel();
        std::thread::spawn(move || {
            // one thread for the checks, so the keys keep the other cores
            let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
            while let Ok(mut job) = rx.recv() {
                while let Ok(newer) = rx.try_recv() {
                    job = newer;
                }
                let mut session = job.session;
                let mut run = || {
                    let r = check::against_pattern(session.pattern(), &job.built, None, None);
                    let m = job.measure.then(|| {
                        let mesh = session.mesh()?;
                        Ok(crate::measure::metrics::metrics(
                            session.pattern(),
                            &job.built,
                            &mesh,
                        ))
                    });
                    (r, m)
                };
                let (r, m) = match &pool {
                    Some(p) => p.install(run),
                    None => run(),
                };
                if tx.send((job.generation, r, m, session)).is_err() {
                    break;
                }
            }
        });
        Worker { jobs, done }
    }
}

impl App {
    /// Take finished background work. True when something changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = self.finish_pending();
        changed |= self.poll_upload();
        changed |= self.poll_neighbours();
        if self.check_due.is_some_and(|t| Instant::now() >= t) {
            self.send_check();
        }
        while let Ok((generation, r, m, session)) = self.worker.done.try_recv() {
            if generation == self.generation {
                self.session.adopt(&session);
                self.checked = Checked {
                    generation,
                    report: Some(r),
                };
                if m.is_some() {
                    self.measured = super::Measured {
                        generation,
                        metrics: m,
                    };
                }
                changed = true;
            }
        }
        if let Some(rx) = &self.slice.measuring {
            match rx.try_recv() {
                Ok(SliceMsg::Fit(f)) => {
                    if let Some(s) = &mut self.slice.result {
                        s.fit = Some(f);
                    }
                    self.slice.measuring = None;
                    changed = true;
                }
                Ok(SliceMsg::Sliced(_)) | Err(mpsc::TryRecvError::Disconnected) => {
                    self.slice.measuring = None;
                    changed = true;
                }
                Err(mpsc::TryRecvError::Empty) => {}
            }
        }
        if let Some(run) = &self.slice.running {
            match run.rx.try_recv() {
                Ok(SliceMsg::Fit(_)) => {}
                Ok(SliceMsg::Sliced(r)) => {
                    let run = self.slice.running.take();
                    match r {
                        Ok(s) => {
                            self.slice.layer = s.paths.pauses_after.first().copied().unwrap_or(0);
                            self.say(format!(
                                "sliced: {} layers, {} , {:.2} m of filament, in {:.1} s",
                                s.output.layers,
                                crate::slice::gcode::duration(s.output.time),
                                s.output.filament / 1000.0,
                                s.seconds
                            ));
                            let mut s = *s;
                            if let Some(k) = s.kept.take() {
                                self.session.adopt(&k);
                            }
                            self.slice.result = Some(s);
                            self.slice.written = None;
                            // the fill measure follows on the same channel
                            self.slice.measuring = run.map(|r| r.rx);
                            self.slice.error = None;
                            self.fault = None;
                        }
                        Err(e) => {
                            self.slice.error = Some(e.clone());
                            self.say_problem(e);
                        }
                    }
                    changed = true;
                }
                Err(mpsc::TryRecvError::Empty) => changed = true, // progress moves
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.slice.running = None;
                    self.say_error("slicing stopped unexpectedly");
                    changed = true;
                }
            }
        }
        changed
    }

    /// Wait (up to `timeout`) until the check of the current design (and
    /// its metrics, with the metrics view open; the neighbours, with their
    /// row open) and any running slice, its fill measure too, have
    /// finished. For tests and scripts.
    pub fn settle(&mut self, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        loop {
            self.poll();
            let checked =
                self.checked.generation == self.generation && self.checked.report.is_some();
            // an open metrics view waits for its figures too
            let measured = self.mode != super::Mode::Metrics || self.metrics().is_some();
            // and an open neighbour row for its designs
            let neighbours = self.neighbours.as_ref().is_none_or(|r| {
                r.cells
                    .iter()
                    .all(|c| c.built.is_some() || c.refused.is_some())
            });
            if checked
                && measured
                && neighbours
                && self.slice.running.is_none()
                && self.slice.measuring.is_none()
            {
                return true;
            }
            if Instant::now() > end {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Ask for the current design's check. It starts once the keys have
    /// paused for [`CHECK_DELAY`], so a run of nudges is not slowed by
    /// checks of designs that are already gone.
    pub(super) fn request_check(&mut self) {
        self.check_due = Some(Instant::now() + CHECK_DELAY);
    }

    pub(super) fn send_check(&mut self) {
        self.check_due = None;
        let _ = self.worker.jobs.send(CheckJob {
            generation: self.generation,
            session: self.session.clone(),
            built: self.built.clone(),
            measure: self.mode == super::Mode::Metrics,
        });
    }

    /// Open the metrics view, the current design measured in the
    /// background if it has not been.
    pub(super) fn open_metrics(&mut self) {
        self.mode = super::Mode::Metrics;
        if self.measured.generation != self.generation || self.measured.metrics.is_none() {
            self.measured = super::Measured::default();
            self.send_check();
        }
    }

    /// The current design's metrics, when they are in (or why there are
    /// none).
    pub fn metrics(
        &self,
    ) -> Option<&Result<crate::measure::metrics::Metrics, crate::error::Problem>> {
        (self.measured.generation == self.generation)
            .then_some(self.measured.metrics.as_ref())
            .flatten()
    }

    /// The check results for the current design, if they are in.
    pub fn report(&self) -> Option<&Result<Report, Problem>> {
        (self.checked.generation == self.generation)
            .then_some(self.checked.report.as_ref())
            .flatten()
    }

    /// Start slicing the current design in the background.
    pub fn start_slice(&mut self) {
        if self.slice.running.is_some() {
            self.say("already slicing");
            return;
        }
        let done = Arc::new(AtomicUsize::new(0));
        let total = Arc::new(AtomicUsize::new(0));
        let (tx, rx) = mpsc::channel();
        // the session, with the relief and layers the last slice or the
        // metrics made where they are this design's
        let (mut session, generation) = (self.session.clone(), self.generation);
        let (d, t) = (done.clone(), total.clone());
        let file = self.file_name();
        let runs = self.slice.runs.clone();
        let stop = Arc::new(AtomicBool::new(false));
        let (stopped, slicing) = (stop.clone(), self.slice.slicing.clone());
        slicing.fetch_add(1, Ordering::Relaxed);
        std::thread::spawn(move || {
            // (counted down however the thread ends)
            struct Ends(Arc<AtomicUsize>);
            impl Drop for Ends {
                fn drop(&mut self) {
                    self.0.fetch_sub(1, Ordering::Relaxed);
                }
            }
            let _ends = Ends(slicing);
            let started = Instant::now();
            let before = session.runs();
            let r = slice_design(&mut session, &file, (&d, &t), &stopped);
            if let Ok(mut all) = runs.lock() {
                all.add(session.runs().since(before));
            }
            if stopped.load(Ordering::Relaxed) {
                return;
            }
            let (r, plan) = match r {
                Ok(Slice {
                    output,
                    gcode,
                    paths,
                    material,
                    printer,
                    width,
                    plan,
                }) => (
                    Ok(Box::new(Sliced {
                        width,
                        fit: None,
                        output,
                        gcode,
                        bounds: paths.frame(),
                        boxes: paths
                            .layers
                            .iter()
                            .map(|l| l.paths.iter().map(BBox::from_points).collect())
                            .collect(),
                        paths,
                        material,
                        printer,
                        generation,
                        seconds: started.elapsed().as_secs_f64(),
                        kept: Some(session),
                    })),
                    Some(plan),
                ),
                Err(e) => (Err(e), None),
            };
            // the slice goes on screen now; the fill measure, which takes
            // as long again, follows
            if tx.send(SliceMsg::Sliced(r)).is_err() {
                return;
            }
            if let Some(plan) = plan {
                let fits = crate::slice::report::plan_fits(&plan);
                let _ = tx.send(SliceMsg::Fit(crate::slice::report::above_fabric(
                    &plan, &fits,
                )));
            }
        });
        self.slice.running = Some(Running {
            done,
            total,
            started: Instant::now(),
            rx,
            stop,
        });
        self.slice.error = None;
        self.say("slicing ...");
    }

    /// Stop the slice going on, if there is one (it ends after the batch
    /// of layers it is laying; what it wrote goes). Returns whether there
    /// was one.
    pub(super) fn stop_slice(&mut self) -> bool {
        match self.slice.running.take() {
            Some(run) => {
                run.stop.store(true, Ordering::Relaxed);
                self.say("slicing stopped");
                true
            }
            None => false,
        }
    }

    /// Write the sliced G-code.
    pub fn write_gcode(&mut self, path: &Path) -> bool {
        let Some(s) = &self.slice.result else {
            self.say_error("nothing sliced yet: press Enter to slice");
            return false;
        };
        let inputs: Vec<&Path> = self.path.as_deref().into_iter().collect();
        let r = crate::output::guard(path, &inputs, crate::output::Kind::Gcode, false)
            .and_then(|()| s.gcode.copy_to(path));
        match r {
            Ok(()) => {
                let hosts = if crate::host::discover().is_ok_and(|h| !h.is_empty()) {
                    " (s sends it to a printer host)"
                } else {
                    ""
                };
                self.say(format!("wrote {}{hosts}", path.display()));
                self.slice.written = Some(path.to_path_buf());
                true
            }
            Err(e) => {
                self.say_error(format!("not written: {e}"));
                false
            }
        }
    }

    /// The G-code file name offered by default.
    pub fn gcode_name(&self) -> String {
        match &self.path {
            Some(p) => p.with_extension("gcode").display().to_string(),
            None => "pattern.gcode".into(),
        }
    }

    /// Cycle the print section's material or printer through the known
    /// profiles.
    pub fn cycle_profile(&mut self, printer: bool) {
        let prof = Profiles::cached();
        let names: Vec<String> = if printer {
            prof.printers
                .iter()
                .map(|x| x.profile.name.clone())
                .collect()
        } else {
            prof.materials
                .iter()
                .map(|x| x.profile.name.clone())
                .collect()
        };
        if names.is_empty() {
            return;
        }
        let mut p = self.pattern().clone();
        let slot = if printer {
            &mut p.print.printer
        } else {
            &mut p.print.material
        };
        let dflt = if printer {
            crate::profile::DEFAULT_PRINTER
        } else {
            crate::profile::DEFAULT_MATERIAL
        };
        let cur = slot.clone().unwrap_or_else(|| dflt.to_string());
        let i = names
            .iter()
            .position(|n| *n == cur)
            .map_or(0, |i| (i + 1) % names.len());
        *slot = Some(names[i].clone());
        let what = format!(
            "print: {} = {}",
            if printer { "printer" } else { "material" },
            names[i]
        );
        let sel = self.sel;
        self.commit(p, &what, sel);
    }
}

/// What a slice in the editor gives.
struct Slice {
    output: crate::slice::gcode::Output,
    gcode: Arc<crate::files::Scratch>,
    /// The toolpaths drawn from the plan.
    paths: Toolpaths,
    material: String,
    printer: String,
    /// The nominal bead width, mm.
    width: f64,
    /// The plan, for the fill measure that follows.
    plan: crate::slice::plan::Plan,
}

/// The slicing setup the command line uses (the pattern's print
/// section and its profiles), the plan, its G-code and its toolpaths. A
/// profile that cannot be read or used is a problem of the print
/// section, which names the profiles.
fn slice_design(
    session: &mut Session,
    file: &str,
    (done, total): (&Arc<AtomicUsize>, &Arc<AtomicUsize>),
    stop: &AtomicBool,
) -> Result<Slice, Problem> {
    let in_print = |e: crate::error::Error| {
        Problem::new(
            vec![crate::error::Key::Field("print".into())],
            e.to_string(),
        )
    };
    let profiles = Profiles::discover().map_err(in_print)?;
    let su = crate::slice::setup::setup(
        &profiles,
        Some(&session.pattern().print),
        &crate::slice::setup::Overrides::default(),
        file,
    )
    .map_err(in_print)?;
    let tick = |k: usize, n: usize| {
        done.store(k, Ordering::Relaxed);
        total.store(n, Ordering::Relaxed);
    };
    let (head, mut planning) = session.start_plan(&su.settings, su.material, su.printer)?;
    // the G-code goes to a file of its own as it is made, not into
    // memory; the layers are kept, for the toolpaths and the fill measure
    let gcode = crate::files::Scratch::new("gcode");
    let mut write = || -> Result<_, Failure> {
        let mut f = std::fs::File::create(gcode.path())?;
        let sink = std::io::BufWriter::with_capacity(1 << 20, crate::files::Writeback::new(&mut f));
        let mut st = Stream::start(
            head.frame(),
            &su.settings,
            su.material,
            su.printer,
            file,
            sink,
        )?;
        let layers = st.planned(&mut planning, &tick, true, |_| {
            !stop.load(Ordering::Relaxed)
        })?;
        let (o, sink) = st.finish()?;
        sink.into_inner().map_err(|e| Failure::Io(e.into_error()))?;
        Ok((o, layers))
    };
    let (o, layers) = write().map_err(|e| match e {
        Failure::Problem(p) => p,
        // (the thread lets it go unseen)
        Failure::Stopped => Problem::new(
            vec![crate::error::Key::Field("print".into())],
            "the slice was stopped",
        ),
        Failure::Io(e) => Problem::new(
            vec![crate::error::Key::Field("print".into())],
            format!(
                "the G-code could not be written to {}: {e}",
                gcode.path().display()
            ),
        )
        .help("make room in the temporary folder (or set TMPDIR to a folder with room)"),
    })?;
    let plan = head.into_plan(layers);
    Ok(Slice {
        output: o,
        gcode: Arc::new(gcode),
        paths: plan.toolpaths(),
        material: su.material.name.clone(),
        printer: su.printer.name.clone(),
        width: su.settings.width,
        plan,
    })
}
