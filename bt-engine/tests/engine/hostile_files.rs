//! Tree files and includes are read only when they are regular files under the size limit,
//! and a file that is not a tree is never echoed (issue 23 #4).

use std::path::{Path, PathBuf};

use bt_engine::format::{self, LoadOptions};

/// A fresh directory under the system's temporary directory, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("bt-engine-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn including(dir: &Scratch, path: &str) -> PathBuf {
    dir.write(
        "main.xml",
        &format!(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="{path}"/>
  <BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree>
</root>"#
        ),
    )
}

/// Every rendering of the diagnostics: headers, helps and miette's snippets.
fn rendered(err: &bt_engine::Diagnostics) -> String {
    let handler =
        miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor());
    let mut out = err.to_plain();
    for r in err.reports() {
        let _ = handler.render_report(&mut out, r.as_ref());
    }
    out
}

#[test]
fn devices_fifos_and_directories_are_refused_without_reading() {
    let dir = Scratch::new("devices");
    let fifo = dir.0.join("pipe.xml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    std::fs::create_dir_all(dir.0.join("folder.xml")).unwrap();
    for (target, what) in [
        ("/dev/zero", "a device"),
        (fifo.to_str().unwrap(), "a FIFO"),
        ("folder.xml", "a directory"),
    ] {
        let err = format::load_file(&including(&dir, target)).unwrap_err();
        let text = rendered(&err);
        assert!(text.contains("main.xml:2:3:"), "{text}");
        assert!(
            text.contains(&format!("is not a regular file ({what})")),
            "{text}"
        );
        // The same for the main file.
        let main = if Path::new(target).is_absolute() {
            PathBuf::from(target)
        } else {
            dir.0.join(target)
        };
        let err = format::load_file(&main).unwrap_err();
        assert!(
            err.to_plain().contains("is not a regular file"),
            "{}",
            err.to_plain()
        );
    }
}

#[test]
fn files_over_the_limit_are_refused() {
    let dir = Scratch::new("large");
    let big = dir.0.join("big.xml");
    // Sparse: 17 MiB of nothing, over the 16 MiB default, written in no time.
    std::fs::File::create(&big)
        .unwrap()
        .set_len(17 * 1024 * 1024)
        .unwrap();
    let err = format::load_file(&including(&dir, "big.xml")).unwrap_err();
    assert!(
        err.to_plain()
            .contains("larger than the 16777216-byte limit"),
        "{}",
        err.to_plain()
    );
    let err = format::load_file(&big).unwrap_err();
    assert!(err.to_plain().contains("larger than"), "{}", err.to_plain());
    // The limit is a setting.
    let small = dir.write(
        "small.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></root>"#,
    );
    let tight = LoadOptions { max_file_bytes: 20 };
    assert!(format::load_file_with(&small, &tight).is_err());
    assert!(format::load_file_with(&small, &LoadOptions::default()).is_ok());
}

#[test]
fn a_file_that_is_not_a_tree_is_named_not_quoted() {
    let dir = Scratch::new("passwd");
    let secret = "root:x:0:0:SECRET-GECOS:/root:/bin/bash\ndaemon:x:1:1:SECRET2:/usr/sbin:/usr/sbin/nologin\n";
    let passwd = dir.write("passwd", secret);
    let yaml = dir.write("config.yaml", "objects:\n  - SECRET-YAML: 1\n");
    let html = dir.write("page.xml", "<html><body>SECRET-HTML</body></html>\n");
    for target in [&passwd, &yaml, &html] {
        let t = target.to_str().unwrap();
        for err in [
            format::load_file(&including(&dir, t)).unwrap_err(),
            format::load_file(target).unwrap_err(),
        ] {
            let text = rendered(&err);
            assert!(!text.contains("SECRET"), "echoed:\n{text}");
            assert!(
                text.contains("is not a BehaviorTree XML/YAML file"),
                "{text}"
            );
        }
    }
    // A real tree with a mistake still gets its diagnostic with a snippet.
    let typo = dir.write(
        "typo.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequenc/></BehaviorTree></root>"#,
    );
    let set = format::load_file(&typo).unwrap();
    let err =
        bt_engine::validate(&bt_engine::Registry::with_builtins(), &set, None, None).unwrap_err();
    assert!(rendered(&err).contains("<Sequenc/>"));
}

#[test]
fn includes_resolve_as_behaviortree_cpp_does() {
    // Relative to the including file's directory, at every level; absolute as given.
    let dir = Scratch::new("resolve");
    dir.write(
        "lib/common.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="Common"><AlwaysSuccess/></BehaviorTree></root>"#,
    );
    dir.write(
        "sub/skills.xml",
        r#"<root BTCPP_format="4"><include path="../lib/common.xml"/><BehaviorTree ID="Skill"><SubTree ID="Common"/></BehaviorTree></root>"#,
    );
    let abs = dir.write(
        "abs.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="Abs"><AlwaysSuccess/></BehaviorTree></root>"#,
    );
    let main = dir.write(
        "main.xml",
        &format!(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="sub/skills.xml"/>
  <include path="{}"/>
  <BehaviorTree ID="Main"><Sequence><SubTree ID="Skill"/><SubTree ID="Abs"/></Sequence></BehaviorTree>
</root>"#,
            abs.display()
        ),
    );
    let set = format::load_file(&main).unwrap();
    assert_eq!(set.docs.len(), 4);
    bt_engine::validate(&bt_engine::Registry::with_builtins(), &set, None, None).unwrap();
}
