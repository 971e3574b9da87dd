# insta's behaviour in every test of the workspace: a snapshot that differs fails its test and nothing is written, so
# that `cargo test` never writes into the source tree. To review new snapshots: `INSTA_UPDATE=new cargo test` and
# then `cargo insta review`, or `cargo insta test --review` (CONTRIBUTING.md, "Snapshots").
behavior:
  update: "no"
