#!/usr/bin/env python3
"""The report pages in a real browser: run every shipped study with the ridestudy binary (or
take a folder a run already wrote), then open each study's report.html and the index in
headless Chromium.

- Each renders: `--screenshot` gives a PNG that is not blank (not all pixels one colour, and
  at least 1 % of them other than the background), and when the first plot is a PNG, the
  plot's own colours are on the screen as many times as in the file: the browser decoded
  the embedded image and drew it at its size.
- The DOM (`--dump-dom`, parsed) holds what the study asked for: the study's name,
  description and text (escaped in the file, the same text once parsed), a figure per plot
  file of plots/ with the file's bytes as its image and a caption, a figure of every kind of
  plot the study names, the status and summary tables, the Pareto front when the study has
  `pareto`, the Sobol' indices (every row of indices.parquet) with [sensitivity]; no script,
  no stylesheet or frame from elsewhere, every image a data URI, every link relative and to
  a file that exists.
- The index links every study's report.

usage: check_reports.py PATH/TO/ridestudy [--studies DIR] [--out DIR]
  --out DIR   check the reports a run already wrote there instead of running the studies
"""
import argparse
import base64
import shutil
import subprocess
import sys
import tempfile
import tomllib
from html.parser import HTMLParser
from pathlib import Path

from PIL import Image

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}


class Node:
    def __init__(self, tag, attrs, parent):
        self.tag, self.attrs, self.parent = tag, dict(attrs), parent
        self.children, self.text = [], []

    def all(self):
        yield self
        for c in self.children:
            yield from c.all()

    def find(self, tag=None, cls=None, **attrs):
        for n in self.all():
            if tag and n.tag != tag:
                continue
            if cls and cls not in (n.attrs.get("class") or "").split():
                continue
            if any(n.attrs.get(k.replace("_", "-")) != v for k, v in attrs.items()):
                continue
            yield n

    def first(self, *args, **kwargs):
        return next(self.find(*args, **kwargs), None)

    def content(self):
        return "".join(self.text_parts())

    def text_parts(self):
        for piece in self.text:
            yield piece if isinstance(piece, str) else "".join(piece.text_parts())


class Tree(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.root = Node("#document", [], None)
        self.at = self.root

    def handle_starttag(self, tag, attrs):
        node = Node(tag, attrs, self.at)
        self.at.children.append(node)
        self.at.text.append(node)
        if tag not in VOID:
            self.at = node

    def handle_startendtag(self, tag, attrs):
        node = Node(tag, attrs, self.at)
        self.at.children.append(node)
        self.at.text.append(node)

    def handle_endtag(self, tag):
        n = self.at
        while n is not None and n.tag != tag:
            n = n.parent
        if n is not None and n.parent is not None:
            self.at = n.parent

    def handle_data(self, data):
        self.at.text.append(data)


def parse(html):
    tree = Tree()
    tree.feed(html)
    tree.close()
    return tree.root


class Browser:
    def __init__(self):
        self.exe = shutil.which("chromium") or shutil.which("chromium-browser")
        if not self.exe:
            sys.exit("no chromium on PATH (apt-get install chromium)")
        self.profile = tempfile.mkdtemp(prefix="ridestudy-chromium-")

    def run(self, *args):
        cmd = [self.exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--disable-extensions", "--hide-scrollbars", f"--user-data-dir={self.profile}", *args]
        out = subprocess.run(cmd, capture_output=True, timeout=120)
        if out.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {out.returncode}: {out.stderr.decode(errors='replace')[-2000:]}")
        return out.stdout

    def dom(self, page):
        return parse(self.run("--dump-dom", page.resolve().as_uri()).decode())

    def screenshot(self, page, png, size=(1280, 2400)):
        self.run(f"--window-size={size[0]},{size[1]}", f"--screenshot={png}", page.resolve().as_uri())
        return Image.open(png).convert("RGB")


def saturated(colour):
    return max(colour) - min(colour) > 60


def check_render(shot, first_png, errors, what):
    """The screenshot is not blank, and shows the first plot's colours as the file has them."""
    colours = shot.getcolors(1 << 24)
    background = max(colours)[0]
    pixels = shot.width * shot.height
    if len(colours) < 2:
        errors.append(f"{what}: the screenshot is blank (one colour)")
        return
    if pixels - background < pixels // 100:
        errors.append(f"{what}: the screenshot is nearly blank ({pixels - background} of {pixels} pixels drawn)")
    if first_png is None:
        return
    on_screen = {c: n for n, c in colours}
    plot = [(n, c) for n, c in Image.open(first_png).convert("RGB").getcolors(1 << 24) if saturated(c)]
    plot.sort(reverse=True)
    for n, c in plot[:12]:
        if on_screen.get(c, 0) < 0.9 * n:
            errors.append(
                f"{what}: the first plot ({first_png.name}) is not drawn: its colour {c} is {n} pixels in the file, "
                f"{on_screen.get(c, 0)} on the screen")
            return


def plot_kinds(study):
    """The kinds of plot a study names: each string of [output] plots, the key of each table."""
    kinds = []
    for p in study.get("output", {}).get("plots", []):
        kinds.append(p if isinstance(p, str) else next(iter(p)))
    if "sensitivity" in study:
        kinds.append("sensitivity")
    return kinds


def rows(table):
    body = table.first("tbody")
    return [r for r in (body or table).find("tr")]


def check_report(browser, folder, file, study, errors):
    name = study["name"]
    page = folder / "report.html"
    if not page.is_file():
        errors.append(f"{name}: no {page}")
        return
    dom = browser.dom(page)
    where = f"{name}/report.html"

    h1 = dom.first("h1")
    if h1 is None or h1.content().strip() != name:
        errors.append(f"{where}: the heading is not the study's name")
    description = study.get("description", "")
    shown = dom.first("p", cls="description")
    if description and (shown is None or shown.content() != description):
        errors.append(f"{where}: the description is not the study's: {shown.content() if shown else None!r}")
    text = dom.first("pre", cls="study")
    if text is None or text.content() != file.read_text():
        errors.append(f"{where}: the study text differs from {file}")

    for tag in ("script", "link", "iframe", "object", "embed", "base"):
        if dom.first(tag) is not None:
            errors.append(f"{where}: a <{tag}> element")
    ids = {n.attrs.get("id") for n in dom.all()}
    for img in dom.find("img"):
        if not (img.attrs.get("src") or "").startswith("data:image/"):
            errors.append(f"{where}: an image from elsewhere: {img.attrs.get('src', '')[:80]}")
    for a in dom.find("a"):
        href = a.attrs.get("href", "")
        if href.startswith("#"):
            if href[1:] not in ids:
                errors.append(f"{where}: the link {href} has no target")
        elif "://" in href or href.startswith("/") or not (folder / href).exists():
            errors.append(f"{where}: the link {href!r} is not to a file of the folder")

    # a figure per plot file, the PNG's bytes embedded, with a caption
    stems = {}
    for f in sorted((folder / "plots").glob("*")):
        if f.suffix in (".png", ".svg"):
            stems.setdefault(f.stem, {})[f.suffix] = f
    figures = {f.attrs.get("data-stem"): f for f in dom.find("figure", cls="plot")}
    first_png = None
    for stem, files in stems.items():
        fig = figures.get(stem)
        if fig is None:
            errors.append(f"{where}: no figure for plots/{stem}")
            continue
        caption = fig.first("figcaption")
        if caption is None or len(caption.content().strip()) < 10:
            errors.append(f"{where}: plots/{stem} has no caption")
        img, svg = fig.first("img"), fig.first("svg")
        if ".png" in files:
            src = img.attrs.get("src", "") if img is not None else ""
            prefix = "data:image/png;base64,"
            if not src.startswith(prefix) or base64.b64decode(src[len(prefix):]) != files[".png"].read_bytes():
                errors.append(f"{where}: the image of plots/{stem} is not plots/{stem}.png")
            if first_png is None and list(figures).index(stem) == 0:
                first_png = files[".png"]
        elif svg is None and img is None:
            errors.append(f"{where}: plots/{stem}.svg is not on the page")
    for stem in figures:
        if stem not in stems:
            errors.append(f"{where}: a figure for {stem}, which plots/ does not hold")
    for kind in plot_kinds(study):
        if not any(s == kind or s.startswith(kind + "-") for s in figures):
            errors.append(f"{where}: the study asks for {kind} plots and the page shows none")

    # the tables
    wanted = ["status", "summary"]
    output = study.get("output", {})
    if "pareto" in output or "pareto" in study.get("optimize", {}):
        wanted.append("front")
    if "sensitivity" in study:
        wanted.append("indices")
    for cls in wanted:
        table = dom.first("table", cls=cls)
        if table is None or not rows(table):
            errors.append(f"{where}: no {cls} table, or an empty one")
    indices = dom.first("table", cls="indices")
    if indices is not None:
        try:
            import pyarrow.parquet as pq
            n = pq.read_metadata(folder / "sensitivity" / "indices.parquet").num_rows
            if len(rows(indices)) != min(n, 500):
                errors.append(f"{where}: {len(rows(indices))} index rows on the page, {n} in indices.parquet")
        except ImportError:
            pass

    with tempfile.TemporaryDirectory() as tmp:
        shot = browser.screenshot(page, Path(tmp) / "shot.png")
        check_render(shot, first_png, errors, where)
    print(f"{name}: {len(figures)} plots, tables {', '.join(wanted)}")


def main():
    args = argparse.ArgumentParser()
    args.add_argument("binary")
    args.add_argument("--studies", default=str(Path(__file__).resolve().parents[2] / "studies"))
    args.add_argument("--out")
    a = args.parse_args()
    studies = Path(a.studies)
    with tempfile.TemporaryDirectory(prefix="ridestudy-reports-") as tmp:
        out = Path(a.out) if a.out else Path(tmp) / "outputs"
        if not a.out:
            run = subprocess.run([str(Path(a.binary).resolve()), "run", str(studies), "--out", str(out), "--quiet"],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                sys.exit(f"the run failed ({run.returncode}):\n{run.stderr[-3000:]}")
        browser = Browser()
        errors = []
        names = []
        for file in sorted(studies.glob("*.toml")):
            study = tomllib.loads(file.read_text())
            if study.get("manual"):
                continue
            names.append(study["name"])
            check_report(browser, out / study["name"], file, study, errors)
        index = out / "index.html"
        if not index.is_file():
            errors.append(f"no {index}")
        else:
            dom = browser.dom(index)
            links = {a.attrs.get("href") for a in dom.find("a")}
            for name in names:
                if f"{name}/report.html" not in links:
                    errors.append(f"index.html: no link to {name}/report.html")
            with tempfile.TemporaryDirectory() as shots:
                check_render(browser.screenshot(index, Path(shots) / "index.png", (1280, 900)), None, errors, "index.html")
        shutil.rmtree(browser.profile, ignore_errors=True)
    for e in errors:
        print(f"error: {e}")
    checked = len(names) + 1
    failed = len({e.split(":")[0] for e in errors})
    print(f"{checked - failed} passed, {failed} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
