//! The domains a server's sessions opened from text, kept checked: a fleet
//! opens a session per search with the same domain text, and parsing and
//! checking it (twice, with the printed query) was a third of the server's
//! work per call under load (docs/performance.md).
//!
//! Bounded in entries and in the text kept, least recently used out, so a
//! client that opens with ever new domains costs at most
//! [`MAX_ENTRIES`] × [`MAX_TEXT_BYTES`]; a domain that does not check is
//! never kept (its diagnostics are rendered anew).

use std::sync::{Arc, Mutex};

use ferret_lang::Domain;

/// How many domains are kept.
pub const MAX_ENTRIES: usize = 16;

/// A longer domain text is parsed anew at every `open`.
pub const MAX_TEXT_BYTES: usize = 256 * 1024;

/// A checked domain, with its text and its queries printed.
#[derive(Clone)]
pub struct Checked {
    /// The text it was parsed from.
    pub text: Arc<str>,
    /// The checked domain.
    pub domain: Arc<Domain>,
    /// Each query as `name = find(...)`, printed from the text.
    pub queries: Arc<Vec<(String, String)>>,
}

impl Checked {
    /// The query `name`, printed; the bare name for a query not printed.
    pub fn printed(&self, name: &str) -> String {
        self.queries
            .iter()
            .find(|(n, _)| n == name)
            .map_or_else(|| name.to_owned(), |(_, p)| p.clone())
    }
}

/// The cache; see the module docs.
#[derive(Default)]
pub struct DomainCache {
    /// Most recently used last.
    entries: Mutex<Vec<Checked>>,
}

impl DomainCache {
    /// The checked domain of `text`: kept, or made by `check` (and kept when
    /// it succeeds and the text is not too long).
    pub fn get_or_check<E>(
        &self,
        text: &str,
        check: impl FnOnce(Arc<str>) -> Result<Checked, E>,
    ) -> Result<Checked, E> {
        if let Some(hit) = self.lookup(text) {
            return Ok(hit);
        }
        // Checked outside the lock: another connection's `open` does not
        // wait for this parse.
        let made = check(text.into())?;
        if text.len() <= MAX_TEXT_BYTES {
            let mut entries = self.lock();
            if !entries.iter().any(|e| *e.text == *text) {
                if entries.len() >= MAX_ENTRIES {
                    entries.remove(0);
                }
                entries.push(made.clone());
            }
        }
        Ok(made)
    }

    /// How many domains are kept.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lookup(&self, text: &str) -> Option<Checked> {
        let mut entries = self.lock();
        let i = entries.iter().position(|e| *e.text == *text)?;
        let hit = entries.remove(i);
        entries.push(hit.clone());
        Some(hit)
    }

    /// The entries; a panic elsewhere while they were held leaves them
    /// whole (each change is one push or remove), so a poisoned lock is
    /// taken as it is.
    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Checked>> {
        self.entries
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = "
        look(?o : object){ robot-actions: (look-at(?o)) }
        feature red(?x : object) by look(?x);
        query q = find(object(?x)):<red(?x)>.
    ";

    fn check(text: Arc<str>) -> Result<Checked, String> {
        let domain = Domain::parse(&text).map_err(|d| format!("{} problems", d.len()))?;
        Ok(Checked {
            text,
            domain: Arc::new(domain),
            queries: Arc::new(vec![("q".into(), "q = printed".into())]),
        })
    }

    #[test]
    fn the_same_text_is_checked_once() {
        let cache = DomainCache::default();
        let mut checks = 0;
        let mut get = |text: &str| {
            cache
                .get_or_check(text, |t| {
                    checks += 1;
                    check(t)
                })
                .unwrap()
        };
        let a = get(DOMAIN);
        let b = get(DOMAIN);
        assert!(Arc::ptr_eq(&a.domain, &b.domain));
        assert_eq!(checks, 1);
        assert_eq!(a.printed("q"), "q = printed");
        assert_eq!(a.printed("other"), "other");
    }

    #[test]
    fn a_domain_that_does_not_check_is_not_kept() {
        let cache = DomainCache::default();
        for _ in 0..2 {
            assert!(cache.get_or_check("feature", check).is_err());
        }
        assert!(cache.is_empty());
    }

    #[test]
    fn the_least_recently_used_goes_first_and_long_texts_are_not_kept() {
        let cache = DomainCache::default();
        // MAX_ENTRIES + 1 texts that differ in a trailing comment.
        let texts: Vec<String> = (0..=MAX_ENTRIES)
            .map(|i| format!("{DOMAIN}\n// {i}"))
            .collect();
        for t in &texts[..MAX_ENTRIES] {
            cache.get_or_check(t, check).unwrap();
        }
        // Text 0 used again, so text 1 is the least recently used.
        cache.get_or_check(&texts[0], check).unwrap();
        cache.get_or_check(&texts[MAX_ENTRIES], check).unwrap();
        assert_eq!(cache.len(), MAX_ENTRIES);
        let mut rechecked = Vec::new();
        for (i, t) in texts.iter().enumerate().take(2) {
            cache
                .get_or_check(t, |x| {
                    rechecked.push(i);
                    check(x)
                })
                .unwrap();
        }
        assert_eq!(rechecked, [1]);
        let long = format!("{DOMAIN}\n//{}", "x".repeat(MAX_TEXT_BYTES));
        cache.get_or_check(&long, check).unwrap();
        assert!(cache.lock().iter().all(|e| e.text.len() <= MAX_TEXT_BYTES));
    }
}
