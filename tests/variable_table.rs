//! The FMU's GUID (its instantiation token) must change whenever the interface an importer
//! relies on changes: a value reference, a name, a causality, a variability, a type or a unit.
//! `tests/data/variable-table.txt` pins the GUID together with that structure; a change of
//! one without the other fails here.

use hydraulic_tensioner::variables::{self, GUID};

const SNAPSHOT: &str = "tests/data/variable-table.txt";

/// The table as an importer binds to it, one variable a line (descriptions, start values and
/// ranges may change without a new GUID).
fn structure() -> String {
    variables::all()
        .map(|v| {
            format!(
                "{} {} {:?} {:?} {:?} {}\n",
                v.vr, v.name, v.causality, v.variability, v.ty, v.unit
            )
        })
        .collect()
}

#[test]
fn the_guid_changes_with_the_table_and_only_with_it() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SNAPSHOT);
    let now = structure();
    if std::env::var_os("UPDATE_VARIABLE_TABLE").is_some() {
        std::fs::write(&path, format!("{}\n{}", GUID, now)).unwrap();
        return;
    }
    let snapshot = std::fs::read_to_string(&path).unwrap();
    let (pinned, rows) = snapshot.split_once('\n').unwrap();
    let update = "then run `UPDATE_VARIABLE_TABLE=1 cargo test --test variable_table` and commit \
                  tests/data/variable-table.txt";
    if rows == now {
        assert_eq!(
            GUID, pinned,
            "variables::GUID changed but the table's structure did not: keep {}, or {}",
            pinned, update
        );
    } else {
        assert_ne!(
            GUID, pinned,
            "the variable table's structure changed (value references, names, causalities, \
             types or units): give variables::GUID a new value, {}",
            update
        );
        panic!("the GUID is new but {} is not: {}", SNAPSHOT, update);
    }
}
