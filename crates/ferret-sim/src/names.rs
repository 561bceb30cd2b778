//! What a name may be: the scenario's, a sector's, an object's id and class,
//! a property's value. Names are printed in narration lines, JSON logs and
//! SVG text, so a control character in one could fake a line of narration
//! or break the XML of a chart.

/// Why `name` cannot be a name (`None`: it can): it is empty, or it holds a
/// control character (named by its code point).
pub(crate) fn name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("is empty".into());
    }
    name.chars().find(|c| c.is_control()).map(|c| {
        format!(
            "contains the control character U+{:04X}, which would corrupt narration and charts",
            u32::from(c)
        )
    })
}
