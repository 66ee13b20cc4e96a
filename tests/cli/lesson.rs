//! `tiltlab lesson check`: the shipped lessons pass; a bad one fails with
//! the file, the step and the key.

use super::{bin, tmp};

#[test]
fn lesson_check_passes_the_shipped_lessons_and_names_a_bad_ones_step_and_key() {
    let files: Vec<_> = std::fs::read_dir("assets/lessons")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    assert!(files.len() >= 6);
    let out = bin()
        .args(["lesson", "check"])
        .args(&files)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout.lines().filter(|l| l.contains(": ok (")).count(),
        files.len(),
        "{stdout}"
    );

    let good = std::fs::read_to_string("assets/lessons/vtail-yaw.toml").unwrap();
    let bad = tmp("bad-lesson.toml");
    std::fs::write(
        &bad,
        good.replace("{ratio_to_preset:normal}", "{ratio_to:normal}"),
    )
    .unwrap();
    let out = bin()
        .args(["lesson", "check"])
        .arg(&files[0])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad-lesson.toml")
            && err.contains("step[1].reveal")
            && err.contains("ratio_to"),
        "{err}"
    );
    assert!(err.contains("1 of 2 lesson files"), "{err}");
}
