#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/ from the repository's
presets, examples, test data and docs (run from anywhere; existing seeds are kept)."""

import hashlib
import pathlib
import re
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"

# Overrides appended to every scenario seed (NUL-separated, as the scenario target reads them).
OVERRIDES = [
    ["simulation.horizon_s=0.5"],
    ["controller.gamma=1e4", "delay.input_s=0.02"],
    ["noise.seed=7", "name=x"],
]


def save(target: str, data: bytes) -> None:
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / hashlib.sha1(data).hexdigest()).write_bytes(data)


def strings(value):
    """Every string inside a parsed TOML value."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from strings(v)


def main() -> None:
    scenarios = sorted((ROOT / "crates" / "scenario" / "presets").glob("*.toml"))
    scenarios += sorted((ROOT / "examples").glob("*.toml"))
    for path in scenarios:
        text = path.read_bytes()
        save("scenario", text)
        for ov in OVERRIDES:
            save("scenario", text + b"\0" + "\0".join(ov).encode())
        doc = tomllib.loads(text.decode())
        if "graph" in doc:
            save("graph", text)
        for s in strings(doc.get("plant", {})):
            save("expression", s.encode())
    for path in sorted(ROOT.glob("crates/*/tests/data/*.urdf")):
        save("urdf", path.read_bytes())
    # URDF text written inline in the tests and sources (raw strings r#"<robot …</robot>"#).
    for path in sorted(ROOT.glob("crates/*/**/*.rs")):
        for robot in re.findall(r'r#"(<robot.*?</robot>)"#', path.read_text(), re.S):
            save("urdf", robot.encode())
    for path in sorted((ROOT / "docs").glob("*.md")):
        for block in re.findall(r"```toml\n(.*?)```", path.read_text(), re.S):
            if re.search(r"^edges\s*=", block, re.M):
                save("graph", block.encode())
    for target in ["scenario", "urdf", "graph", "expression"]:
        count = len(list((CORPUS / target).iterdir()))
        print(f"{target}: {count} seeds")


if __name__ == "__main__":
    main()
