//! What a slice may not start: a model that does not fit the printer, or
//! one that would lay more bead than one slice may hold.

use crate::error::{Key, Problem};
use crate::mesh::Mesh;
use crate::profile::Printer;
use crate::slice::Settings;
use crate::slice::flow::Flow;

/// The model fits the printer: its bed, and its height once every pause
/// has raised what follows by the fabric.
pub(super) fn within_printer(mesh: &Mesh, s: &Settings, p: &Printer) -> Result<(), Problem> {
    let (lo, hi) = mesh.bbox();
    let size = hi - lo;
    if let Some(why) = p.bed_misfit(size.truncate()) {
        return Err(Problem::field(
            "print",
            "printer",
            why,
            "use a smaller fabric or design, or a printer with a larger bed",
        )
        .from_flag(s.flags.printer.as_deref()));
    }
    let pause_count = 1 + s.pause_at.len();
    let on_fabric = size.z + s.fabric_thickness * pause_count as f64;
    if on_fabric > p.max_height {
        return Err(Problem::field(
            "print",
            "printer",
            format!(
                "the model is {:.1} mm high, {:.1} mm on the fabric, more than the printer's {} mm",
                size.z, on_fabric, p.max_height
            ),
            "a lower relief or a taller printer",
        )
        .from_flag(
            s.flags
                .printer
                .as_deref()
                .or(s.flags.fabric_thickness.as_deref()),
        ));
    }
    Ok(())
}

/// The most bead one slice may lay, mm. The plan and its G-code are held
/// whole until they are written, about 120 bytes of text a millimetre of
/// bead: 30 km is some 3.5 GB of G-code, three times a 1 m panel of the
/// 32 × 32 swirl (9 km).
pub const MAX_BEAD_MM: f64 = 30e6;

/// The bead a print lays, worked out from the mesh's volume before any
/// layer is cut (the volume over the layer height is the layers' area,
/// over the bead spacing their length), within [`MAX_BEAD_MM`]: a tall
/// relief at thin layers (2,500 layers of the default) once grew past
/// 4 GB and aborted after 40 s.
pub(super) fn within_work(mesh: &Mesh, s: &Settings) -> Result<(), Problem> {
    let h = s.layer_height;
    let spacing = Flow {
        width: s.width,
        height: h,
    }
    .spacing();
    let volume = mesh.volume().abs();
    let bead = volume / (h * spacing);
    if bead <= MAX_BEAD_MM {
        return Ok(());
    }
    let layers = (mesh.bbox().1.z - mesh.bbox().0.z) / h;
    Err(Problem::new(
        vec![Key::Field("relief".into()), Key::Field("height".into())],
        format!(
            "this print would lay about {:.0} km of bead ({:.0} mm³ in {:.0} layers of {} mm), more than the {:.0} km one slice may hold",
            bead / 1e6,
            volume,
            layers.ceil(),
            crate::pattern::validate::num(h),
            MAX_BEAD_MM / 1e6
        ),
    )
    .help("a lower relief, thicker layers (--layer-height), or a smaller fabric")
    .from_flag(s.flags.layer_height.as_deref()))
}
