#!/usr/bin/env python3
"""Renders every gallery photo in every style preset and writes an index.html contact sheet.

    python3 gallery/build.py [--quick] [--stipple build/release/app/stipple] [--out gallery/out]

Each render writes <out>/<photo>/<style>.png, .svg and .pdf (each records its effective
style and seed, so it can be repeated) and a thumbnail under <out>/thumbs/ (oiiotool, when
installed; else the sheet shows the PNG itself). The sheet gives each render's preset, dot
count and seconds, as `stipple render` reports them. --quick renders at 100 dpi.
"""

import argparse
import concurrent.futures
import html
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
SUMMARY = re.compile(r"^(\d+) dots .*, style (\S+), ([0-9.]+) s$", re.M)


def bundled_styles(stipple):
    listing = subprocess.run([stipple, "styles"], check=True, capture_output=True, text=True)
    return [line.split()[0] for line in listing.stdout.splitlines() if line.strip()]


def render(stipple, photo, style, out, dpi, thumb_px):
    folder = out / photo.stem
    folder.mkdir(parents=True, exist_ok=True)
    files = {ext: folder / f"{style}.{ext}" for ext in ("png", "svg", "pdf")}
    command = [stipple, "render", str(photo), "--style", style]
    for path in files.values():
        command += ["-o", str(path)]
    if dpi:
        command += ["--dpi", str(dpi)]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)}: {result.stderr.strip()}")
    match = SUMMARY.search(result.stdout)
    if not match:
        raise RuntimeError(f"{' '.join(command)}: no summary in {result.stdout!r}")
    thumb = files["png"]
    if shutil.which("oiiotool"):
        thumb = out / "thumbs" / f"{photo.stem}-{style}.png"
        thumb.parent.mkdir(exist_ok=True)
        subprocess.run(["oiiotool", str(files["png"]), "--fit", f"{thumb_px}x{thumb_px}",
                        "-o", str(thumb)], check=True, capture_output=True)
    return {"photo": photo.stem, "style": style, "dots": int(match.group(1)),
            "seconds": float(match.group(3)), "files": files, "thumb": thumb}


def write_index(out, photos, styles, renders):
    def rel(path):
        return html.escape(os.path.relpath(path, out))

    rows = []
    for photo in photos:
        cells = [f"<th>{html.escape(photo.stem)}</th>"]
        for style in styles:
            r = renders[(photo.stem, style)]
            links = " ".join(f'<a href="{rel(p)}">{ext.upper()}</a>' for ext, p in r["files"].items())
            cells.append(
                f'<td><a href="{rel(r["files"]["png"])}"><img src="{rel(r["thumb"])}" '
                f'alt="{html.escape(photo.stem)} in {html.escape(style)}"></a>'
                f'<div class="caption"><b>{html.escape(style)}</b> &middot; {r["dots"]:,} dots '
                f'&middot; {r["seconds"]:.2f} s<br>{links}</div></td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    head = "".join(f"<th>{html.escape(s)}</th>" for s in styles)
    (out / "index.html").write_text(f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>stipple gallery</title>
<style>
body {{ font: 14px sans-serif; margin: 16px; background: #fafafa; }}
table {{ border-collapse: collapse; }}
td, th {{ padding: 6px; vertical-align: top; text-align: center; }}
img {{ max-width: 220px; max-height: 220px; border: 1px solid #ccc; background: #fff; }}
.caption {{ font-size: 12px; margin-top: 4px; }}
</style></head><body>
<h1>stipple gallery</h1>
<p>Every photo of gallery/photos (licenses: gallery/photos/LICENSES.md) in every style preset.
Each output records its effective style and seed.</p>
<table><tr><th></th>{head}</tr>
{chr(10).join(rows)}
</table></body></html>
""")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stipple", default=str(HERE.parent / "build/release/app/stipple"))
    parser.add_argument("--photos-dir", default=str(HERE / "photos"))
    parser.add_argument("--photos", help="comma-separated file names (default: all)")
    parser.add_argument("--styles", help="comma-separated style names (default: all bundled)")
    parser.add_argument("--out", default=str(HERE / "out"))
    parser.add_argument("--dpi", type=float, help="override every preset's page.dpi")
    parser.add_argument("--quick", action="store_true", help="render at 100 dpi")
    parser.add_argument("--thumb", type=int, default=440, help="thumbnail size, pixels")
    parser.add_argument("--jobs", type=int, default=2, help="renders at once (default 2)")
    args = parser.parse_args()

    photos_dir = pathlib.Path(args.photos_dir)
    if args.photos:
        photos = [photos_dir / name for name in args.photos.split(",")]
    else:
        photos = sorted(p for p in photos_dir.iterdir()
                        if p.suffix.lower() in (".png", ".jpg", ".jpeg", ".tif", ".tiff"))
    styles = args.styles.split(",") if args.styles else bundled_styles(args.stipple)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    dpi = args.dpi or (100 if args.quick else None)

    start = time.monotonic()
    renders = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        jobs = {pool.submit(render, args.stipple, p, s, out, dpi, args.thumb): (p.stem, s)
                for p in photos for s in styles}
        for job in concurrent.futures.as_completed(jobs):
            r = job.result()
            renders[jobs[job]] = r
            print(f"{r['photo']:>20} {r['style']:<10} {r['dots']:>8} dots {r['seconds']:6.2f} s",
                  flush=True)
    write_index(out, photos, styles, renders)
    print(f"{len(renders)} renders in {time.monotonic() - start:.1f} s -> {out / 'index.html'}")


if __name__ == "__main__":
    try:
        main()
    except (RuntimeError, subprocess.CalledProcessError, OSError) as e:
        sys.exit(f"gallery: {e}")
