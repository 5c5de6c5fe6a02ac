//! A sweep cut into shards, one per machine or job, and the shards'
//! CSV files merged back into the one the whole sweep writes.
//!
//! Shard K of N takes the variants whose index i has i mod N = K − 1, so
//! each holds every N-th variant and they take about as long. A shard's
//! CSV is the sweep's own, its rows only, after one line that says which
//! shard of which sweep it is:
//!
//! ```text
//! # tessera sweep shard 2/3 of 24 variants, sweep 1f0c…
//! variant,repeat.count,…
//! 1,8,…
//! ```
//!
//! The merge checks that every file is a shard of the same sweep (the
//! pattern's text and the settings, hashed), with the same header, that
//! no shard is given twice and none is missing, and that each holds
//! exactly its own variants; it then writes the rows in index order, byte
//! for byte the CSV the unsharded sweep writes.

use std::path::Path;

use sha2::{Digest, Sha256};

use super::Setting;
use crate::error::{Diagnostic, Error, Result};

/// Most variants a sharded sweep may have in all; each shard still holds
/// at most [`super::MAX_VARIANTS`].
pub const MAX_TOTAL: usize = 1_000_000;

/// `--shard K/N`: the K-th of N, K counted from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl Shard {
    /// The whole sweep, as one shard.
    pub const WHOLE: Shard = Shard { k: 1, n: 1 };

    /// `K/N`, 1 ≤ K ≤ N.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |why: String| {
            Error::usage(
                format!("--shard {text}"),
                why,
                "--shard K/N takes shard K of N, 1 ≤ K ≤ N: --shard 2/3, or --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT",
            )
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("a shard is K/N".into()))?;
        let num = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad(format!("{:?} is not a whole number", s.trim())))
        };
        let (k, n) = (num(k)?, num(n)?);
        if n == 0 || k == 0 || k > n {
            return Err(bad(format!("there is no shard {k} of {n}")));
        }
        if n > MAX_TOTAL {
            return Err(bad(format!("{n} shards, more than {MAX_TOTAL}")));
        }
        Ok(Shard { k, n })
    }

    /// Whether variant `i` (from 0) is this shard's.
    pub fn holds(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// How many of `total` variants are this shard's.
    pub fn count(&self, total: usize) -> usize {
        if total < self.k {
            0
        } else {
            (total - self.k) / self.n + 1
        }
    }

    /// This shard's variants of `total`, in order.
    pub fn indices(&self, total: usize) -> impl Iterator<Item = usize> + use<> {
        (self.k - 1..total).step_by(self.n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// What names one sweep: the pattern's text and the settings, hashed (the
/// first 16 hex digits of SHA-256), so that shards of another sweep, or of
/// the same sweep of an edited pattern, are not merged with it.
pub fn fingerprint(pattern_text: &str, settings: &[Setting], total: usize) -> String {
    let mut h = Sha256::new();
    h.update(pattern_text.as_bytes());
    for s in settings {
        h.update(b"\0");
        h.update(s.key.as_bytes());
        for v in &s.values {
            h.update(b"\x1f");
            h.update(v.to_string().as_bytes());
        }
    }
    h.update(total.to_le_bytes());
    h.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

const MARK: &str = "# tessera sweep shard ";

/// The first line of shard `s`'s CSV.
pub fn first_line(s: Shard, total: usize, fingerprint: &str) -> String {
    format!("{MARK}{s} of {total} variants, sweep {fingerprint}\n")
}

/// A shard's file, read.
struct Part {
    file: String,
    shard: Shard,
    total: usize,
    sweep: String,
    header: csv::StringRecord,
    /// (variant, its record, line in the file).
    rows: Vec<(usize, csv::StringRecord, u64)>,
}

fn at(file: &str, line: usize, message: String, help: &str) -> Error {
    Error::Input(vec![Diagnostic {
        file: file.into(),
        line,
        column: if line > 0 { 1 } else { 0 },
        rule: None,
        key: None,
        message,
        help: Some(help.into()),
    }])
}

const SHARD_HELP: &str = "write each shard with `tessera sweep PATTERN --set … --shard K/N -o part-K.csv`, then merge them all";

fn read(file: &str, text: &str) -> Result<Part> {
    let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
    let not_shard = || {
        at(
            file,
            1,
            format!("this is not a shard of a sweep: its first line is not `{MARK}K/N of …`"),
            SHARD_HELP,
        )
    };
    let spec = first.strip_prefix(MARK).ok_or_else(not_shard)?;
    // "K/N of TOTAL variants, sweep HASH"
    let words: Vec<&str> = spec.split_whitespace().collect();
    let (shard, total, sweep) = match words.as_slice() {
        [s, "of", t, "variants,", "sweep", h] => (
            Shard::parse(s).map_err(|_| not_shard())?,
            t.parse::<usize>().map_err(|_| not_shard())?,
            h.to_string(),
        ),
        _ => return Err(not_shard()),
    };
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(rest.as_bytes());
    let mut records = r.records();
    let bad_csv = |e: csv::Error| {
        let line = e.position().map_or(0, |p| p.line() as usize + 1);
        at(
            file,
            line,
            format!("the CSV cannot be read: {e}"),
            "the file was cut short or changed: write the shard again",
        )
    };
    let header = match records.next() {
        Some(h) => h.map_err(bad_csv)?,
        None => {
            return Err(at(
                file,
                2,
                "the shard has no header line".into(),
                "the file was cut short: write the shard again",
            ));
        }
    };
    let mut rows = Vec::new();
    for rec in records {
        let rec = rec.map_err(bad_csv)?;
        let line = rec.position().map_or(0, |p| p.line() + 1);
        let i = rec
            .get(0)
            .and_then(|v| v.parse::<usize>().ok())
            .ok_or_else(|| {
                at(
                    file,
                    line as usize,
                    format!(
                        "{:?} is not a variant's index",
                        rec.get(0).unwrap_or_default()
                    ),
                    "the first column is the variant, counted from 0",
                )
            })?;
        rows.push((i, rec, line));
    }
    Ok(Part {
        file: file.into(),
        shard,
        total,
        sweep,
        header,
        rows,
    })
}

/// Variants listed as a short text: `1, 4, 7 and 9 more`.
fn some(list: &[usize]) -> String {
    let head: Vec<String> = list.iter().take(5).map(|i| i.to_string()).collect();
    if list.len() > 5 {
        format!("{} and {} more", head.join(", "), list.len() - 5)
    } else {
        head.join(", ")
    }
}

/// The shards' files (each a name and its text) merged into the sweep's
/// whole CSV; and its number of variants.
pub fn merge(files: &[(String, String)]) -> Result<(String, usize)> {
    let parts: Vec<Part> = files
        .iter()
        .map(|(f, t)| read(f, t))
        .collect::<Result<_>>()?;
    let Some(first) = parts.first() else {
        return Err(Error::usage(
            "--merge",
            "no shards to merge",
            "--merge part-*.csv -o all.csv",
        ));
    };
    same_sweep(first, &parts[1..])?;
    each_shard_once(first, &parts)?;
    let rows = variants(first.total, &parts)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(&first.header);
    for r in rows.into_iter().flatten() {
        let _ = w.write_record(r);
    }
    let bytes = w.into_inner().unwrap_or_default();
    Ok((String::from_utf8(bytes).unwrap_or_default(), first.total))
}

/// The `rest` of the shards are of `first`'s sweep, with its header.
fn same_sweep(first: &Part, rest: &[Part]) -> Result<()> {
    for p in rest {
        if (p.sweep.as_str(), p.total, p.shard.n)
            != (first.sweep.as_str(), first.total, first.shard.n)
        {
            return Err(at(
                &p.file,
                1,
                format!(
                    "shard {} of {} variants of sweep {} cannot be merged with {}'s shard {} of {} variants of sweep {}",
                    p.shard, p.total, p.sweep, first.file, first.shard, first.total, first.sweep
                ),
                "merge the shards of one sweep: the same pattern, the same --set values and the same N",
            ));
        }
        if p.header != first.header {
            return Err(at(
                &p.file,
                2,
                format!("its header differs from {}'s", first.file),
                "every shard must come from the same tessera and the same options (--slice, --report)",
            ));
        }
    }
    Ok(())
}

/// Each of `first`'s sweep's shards that holds a variant is in `parts`,
/// once.
fn each_shard_once(first: &Part, parts: &[Part]) -> Result<()> {
    let total = first.total;
    // each shard once
    let n = first.shard.n;
    let mut by_shard: Vec<Option<&Part>> = vec![None; n];
    for p in parts {
        let slot = &mut by_shard[p.shard.k - 1];
        if let Some(other) = slot {
            return Err(at(
                &p.file,
                1,
                format!(
                    "shard {} is given twice: here and in {}",
                    p.shard, other.file
                ),
                "give each shard's file once",
            ));
        }
        *slot = Some(p);
    }
    let missing: Vec<Shard> = (1..=n)
        .map(|k| Shard { k, n })
        .filter(|s| by_shard[s.k - 1].is_none() && s.count(total) > 0)
        .collect();
    if let Some(s) = missing.first() {
        let names: Vec<String> = missing.iter().map(|s| s.to_string()).collect();
        let lost: Vec<usize> = s.indices(total).collect();
        return Err(Error::usage(
            "--merge",
            format!(
                "shard{} {} of the sweep {} missing: shard {s} holds variants {}",
                if missing.len() > 1 { "s" } else { "" },
                names.join(", "),
                if missing.len() > 1 { "are" } else { "is" },
                some(&lost)
            ),
            format!("run `tessera sweep … --shard {s}` and merge its file with the others"),
        ));
    }
    Ok(())
}

/// The `total` variants' rows, in order: each shard of `parts` holds
/// exactly its own variants, once.
fn variants(total: usize, parts: &[Part]) -> Result<Vec<Option<&csv::StringRecord>>> {
    // each shard holds exactly its own variants, once
    let mut rows: Vec<Option<&csv::StringRecord>> = vec![None; total];
    for p in parts {
        for (i, rec, line) in &p.rows {
            if *i >= total || !p.shard.holds(*i) {
                return Err(at(
                    &p.file,
                    *line as usize,
                    format!("variant {i} is not shard {}'s", p.shard),
                    "the file was changed: write the shard again",
                ));
            }
            if rows[*i].replace(rec).is_some() {
                return Err(at(
                    &p.file,
                    *line as usize,
                    format!("variant {i} appears twice"),
                    "the file was changed: write the shard again",
                ));
            }
        }
        let lost: Vec<usize> = p
            .shard
            .indices(total)
            .filter(|i| rows[*i].is_none())
            .collect();
        if !lost.is_empty() {
            return Err(at(
                &p.file,
                0,
                format!(
                    "variant{} {} of shard {} {} missing",
                    if lost.len() > 1 { "s" } else { "" },
                    some(&lost),
                    p.shard,
                    if lost.len() > 1 { "are" } else { "is" }
                ),
                "the file was cut short: write the shard again",
            ));
        }
    }
    Ok(rows)
}

/// The files of `--merge`, read.
pub fn read_files(paths: &[std::path::PathBuf]) -> Result<Vec<(String, String)>> {
    paths
        .iter()
        .map(|p: &std::path::PathBuf| {
            let text = std::fs::read_to_string(Path::new(p)).map_err(|source| Error::Read {
                path: p.clone(),
                source,
            })?;
            Ok((p.display().to_string(), text))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_variant_once() {
        for total in [0, 1, 5, 24, 25] {
            for n in 1..=7 {
                let mut seen = vec![0; total];
                for k in 1..=n {
                    let s = Shard { k, n };
                    let got: Vec<usize> = s.indices(total).collect();
                    assert_eq!(got.len(), s.count(total), "{s} of {total}");
                    for i in got {
                        assert!(s.holds(i));
                        seen[i] += 1;
                    }
                }
                assert!(seen.iter().all(|&c| c == 1), "{n} shards of {total}");
            }
        }
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("3").is_err());
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
    }
}
