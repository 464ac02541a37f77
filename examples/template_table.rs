//! Prints the template quality table of docs/templates.md.
fn main() {
    print!(
        "{}",
        boximprint::template::sweep::markdown(&boximprint::template::sweep::run())
    );
}
