//! A calibration written out: as the domain's `sensor` items, patched into
//! a domain's source, or as a report of how far the declared rates were.

use std::fmt::Write;

use ferret_lang::Domain;
use ferret_lang::ast::Item;
use ferret_lang::model::{FeatureKind, Rates, Slot, TemplateId};

use crate::Calibration;
use crate::band::band_text;
use crate::error::{CalibrateError, CalibrateErrorKind};

/// `n thing` or `n things`.
fn count(n: usize, thing: &str) -> String {
    if n == 1 {
        format!("1 {thing}")
    } else {
        format!("{n} {thing}s")
    }
}

/// A probability with at most six decimals, trailing zeros dropped.
fn number(x: f64) -> String {
    let s = format!("{:.6}", x.clamp(0.0, 1.0));
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() { "0".into() } else { s.into() }
}

/// The rates as written, kept within what the checker accepts: for a
/// template reading a feature of n values, `tpr + (n − 1)·fpr ≤ 1`.
fn rates_text(r: Rates, wrong_values: u32) -> String {
    let fpr: f64 = number(r.fpr).parse().unwrap_or(r.fpr);
    let mut tpr: f64 = number(r.tpr).parse().unwrap_or(r.tpr);
    let most = 1.0 - f64::from(wrong_values) * fpr;
    if tpr > most {
        tpr = (most * 1e6).floor() / 1e6;
    }
    format!(
        "tpr: {}, fpr: {}, undecided: {}",
        number(tpr),
        number(fpr),
        number(r.undecided)
    )
}

/// The most wrong values a reading of `template` can name (n − 1 over the
/// valued features it reads; 1 for boolean ones).
fn wrong_values(domain: &Domain, template: TemplateId) -> u32 {
    domain
        .features()
        .iter()
        .filter_map(|f| match f.kind() {
            FeatureKind::Simple(s) if s.template() == template => {
                Some((s.values().len() as u32).saturating_sub(1).max(1))
            }
            _ => None,
        })
        .max()
        .unwrap_or(1)
}

impl Calibration {
    /// The templates calibrated, in the domain's order.
    fn templates(&self, domain: &Domain) -> Vec<TemplateId> {
        let mut t: Vec<TemplateId> = self
            .estimates
            .iter()
            .filter_map(|e| domain.template_id(&e.template))
            .collect();
        t.dedup();
        t
    }

    /// The `sensor` item of `template`: the estimates where there were
    /// readings, the declared rates of the bands without any.
    fn item(&self, domain: &Domain, template: TemplateId) -> String {
        let name = domain.template(template).name();
        let model = domain.sensor(template);
        let wrong = wrong_values(domain, template);
        let rates = |slot: Slot| match self.estimate(name, slot) {
            Some(e) => (e.rates(), ""),
            None => (model.rates(slot), " // no reading: as declared"),
        };
        if model.bands().is_empty() {
            let (r, note) = rates(Slot::Otherwise);
            return format!("sensor {name} {{ {} }};{note}", rates_text(r, wrong));
        }
        let mut slots: Vec<Slot> = (0..model.bands().len()).map(Slot::Band).collect();
        if model.otherwise().is_some() {
            slots.push(Slot::Otherwise);
        }
        let mut out = format!("sensor {name} {{\n");
        for (i, slot) in slots.iter().enumerate() {
            let (r, note) = rates(*slot);
            let case = match slot {
                Slot::Band(_) => format!("when {}", band_text(model, *slot)),
                Slot::Otherwise => "otherwise".to_owned(),
            };
            let sep = if i + 1 < slots.len() { "," } else { "" };
            let _ = writeln!(out, "  {case} {{ {} }}{sep}{note}", rates_text(r, wrong));
        }
        out.push_str("};");
        out
    }

    /// The calibrated `sensor` items, one per template read, as domain
    /// source: give them in place of the domain's own.
    pub fn fragment(&self, domain: &Domain) -> String {
        let mut out = format!(
            "// Calibrated by `ferret calibrate` ({}, {}, {}).\n",
            self.method_text(),
            count(self.episodes, "episode"),
            count(self.readings, "reading")
        );
        for t in self.templates(domain) {
            out.push_str(&self.item(domain, t));
            out.push('\n');
        }
        out
    }

    /// `source` (the text of `domain`) with the `sensor` item of every
    /// template calibrated replaced by its calibrated one (added at the end
    /// for a template that had none). The result is checked.
    pub fn patch(&self, domain: &Domain, source: &str) -> Result<String, CalibrateError> {
        let patch_error = |why: String| CalibrateError::new(CalibrateErrorKind::Patch, why);
        let file = ferret_lang::parse(source).map_err(|d| {
            patch_error(format!(
                "the domain to patch does not parse: {}",
                d.first().map_or("", |d| d.message.as_str())
            ))
        })?;
        let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
        let mut appended = String::new();
        for t in self.templates(domain) {
            let name = domain.template(t).name();
            let item = self.item(domain, t);
            let at = file.items.iter().find_map(|i| match i {
                Item::Sensor(s) if s.template.text == name => Some(s.span.start..s.span.end),
                _ => None,
            });
            match at {
                Some(r) => edits.push((r, item)),
                None => {
                    appended.push_str(&item);
                    appended.push('\n');
                }
            }
        }
        edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
        let mut out = source.to_owned();
        for (r, text) in edits {
            out.replace_range(r, &text);
        }
        if !appended.is_empty() {
            if !out.ends_with('\n') {
                out.push('\n');
            }
            out.push_str(&format!(
                "\n// Calibrated by `ferret calibrate` ({}, {}).\n{appended}",
                self.method_text(),
                count(self.episodes, "episode")
            ));
        }
        Domain::parse(&out).map_err(|d| {
            patch_error(format!(
                "the patched domain does not check: {}",
                d.first().map_or("", |d| d.message.as_str())
            ))
        })?;
        Ok(out)
    }

    /// The method, with the features fitted one holder per world.
    fn method_text(&self) -> String {
        if self.unique.is_empty() {
            self.method.to_owned()
        } else {
            format!(
                "{}, one holder per world: {}",
                self.method,
                self.unique.join(", ")
            )
        }
    }

    /// A table of the estimates against the declared rates, in words.
    pub fn report(&self) -> String {
        let mut out = format!(
            "{} calibration{}: {}, {}",
            self.method,
            if self.unique.is_empty() {
                String::new()
            } else {
                format!(" (one holder per world: {})", self.unique.join(", "))
            },
            count(self.episodes, "episode"),
            count(self.readings, "reading")
        );
        if self.method == "labelled" {
            let _ = write!(out, " ({} of labelled facts)", self.labelled_readings);
        } else {
            let _ = write!(out, " ({} iterations)", self.iterations);
        }
        let chose = self.holders == Some(crate::HolderModel::Chosen);
        if chose && (!self.tests.is_empty() || !self.untested.is_empty()) {
            // Why each feature was fitted as it was: the user may know the
            // worlds better, and --unique overrides the choice.
            let _ = write!(
                out,
                "\none holder per world where the logs' likelihood gains more than its price + {:.1} over independent facts (--unique or --independent choose instead):",
                crate::MARGIN
            );
            for t in &self.tests {
                let _ = write!(
                    out,
                    "\n  {}: {:+.1}, price {:.1}: {}",
                    t.feature,
                    t.gain,
                    t.price,
                    if t.chosen() {
                        "one holder per world"
                    } else {
                        "independent facts"
                    }
                );
            }
            for u in &self.untested {
                let _ = write!(
                    out,
                    "\n  {}: not tried, independent facts: {}",
                    u.feature, u.why
                );
            }
        } else if self.holders == Some(crate::HolderModel::Independent) {
            // The bias is large (−0.08 on series 1) and its interval
            // confident, and only the user knows the worlds.
            out.push_str(
                "\nfacts fitted one by one, as asked: where a search stops once it finds what it looks for and each world holds at most one object with a feature (one marked object), this reads that feature's sensor low; --unique FEATURE fits it per run, and without --independent calibrate chooses (docs/calibrate.md)",
            );
        }
        out.push_str("\nrates: estimate [95 % interval] (declared); * the declared rate is outside the interval\n");
        for e in &self.estimates {
            let _ = writeln!(out, "{} {}: {} readings", e.template, e.band, e.readings);
            let [tpr, fpr, undecided] = e.declared;
            for (name, r, d) in [
                ("tpr", e.tpr, tpr),
                ("fpr", e.fpr, fpr),
                ("undecided", e.undecided, undecided),
            ] {
                let mark = if r.contains(d) { "" } else { " *" };
                let _ = writeln!(
                    out,
                    "  {name:<9} {} [{}, {}] ({}){mark}",
                    number(r.value),
                    number(r.low),
                    number(r.high),
                    number(d)
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        let table = [
            (0.7, "0.7"),
            (0.002083333, "0.002083"),
            (0.0, "0"),
            (1.0, "1"),
            (0.85, "0.85"),
        ];
        for (x, want) in table {
            assert_eq!(number(x), want, "{x}");
        }
    }

    /// 0.981 + 4 · 0.0051 = 1.0014 > 1: tpr is lowered to 1 − 4 · 0.0051.
    #[test]
    fn valued_rates_stay_within_one() {
        let r = Rates {
            tpr: 0.981,
            fpr: 0.0051,
            undecided: 0.0,
        };
        assert_eq!(rates_text(r, 4), "tpr: 0.9796, fpr: 0.0051, undecided: 0");
        assert_eq!(rates_text(r, 1), "tpr: 0.981, fpr: 0.0051, undecided: 0");
    }
}
