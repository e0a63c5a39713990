#!/usr/bin/env python3
"""Renders every gallery photo in every style preset and writes an index.html contact sheet.

    python3 gallery/build.py [--quick] [--stipple build/release/app/stipple] [--out gallery/out]

Each render writes <out>/<photo>/<style>.png, .svg and .pdf (each records its effective
style and seed, so it can be repeated) and a thumbnail under <out>/thumbs/ (oiiotool, when
installed; else the sheet shows the PNG itself) that keeps the render's aspect ratio. The sheet
gives each render's preset, dot count and seconds, as `stipple render` reports them, one
section per photo whose cards wrap, so it never scrolls sideways; each thumbnail sits in a
square frame filled with its preset's paper colour. --quick renders at 100 dpi.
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
import tomllib

HERE = pathlib.Path(__file__).resolve().parent
SUMMARY = re.compile(r"^(\d+) dots .*, style (\S+), ([0-9.]+) s$", re.M)
COLOR = re.compile(r"^#(?:[0-9a-fA-F]{3}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})$")


def bundled_styles(stipple):
    listing = subprocess.run([stipple, "styles"], check=True, capture_output=True, text=True)
    return [line.split()[0] for line in listing.stdout.splitlines() if line.strip()]


def paper_color(stipple, style):
    """The [paper] color of `style` as `stipple styles show` gives it (a CSS hex colour)."""
    shown = subprocess.run([stipple, "styles", "show", style], check=True, capture_output=True,
                           text=True)
    try:
        color = tomllib.loads(shown.stdout)["paper"]["color"]
    except (tomllib.TOMLDecodeError, KeyError, TypeError) as e:
        raise RuntimeError(f"stipple styles show {style}: no [paper] color ({e})") from e
    if not isinstance(color, str) or not COLOR.match(color):
        raise RuntimeError(f"stipple styles show {style}: [paper] color {color!r} is not #hex")
    return color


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
        # pad=0 keeps the render's aspect ratio (a plain --fit pads to a square with black);
        # --origin and --fullpixels make the resized pixels the whole image.
        subprocess.run(["oiiotool", str(files["png"]), "--fit:pad=0", f"{thumb_px}x{thumb_px}",
                        "--origin", "+0+0", "--fullpixels", "-o", str(thumb)],
                       check=True, capture_output=True)
    return {"photo": photo.stem, "style": style, "dots": int(match.group(1)),
            "seconds": float(match.group(3)), "files": files, "thumb": thumb}


def write_index(out, photos, styles, papers, renders):
    def rel(path):
        return html.escape(os.path.relpath(path, out))

    sections = []
    for photo in photos:
        cards = []
        for style in styles:
            r = renders[(photo.stem, style)]
            links = " ".join(f'<a href="{rel(p)}">{ext.upper()}</a>' for ext, p in r["files"].items())
            cards.append(
                f'<figure><a href="{rel(r["files"]["png"])}"><img class="thumb" '
                f'src="{rel(r["thumb"])}" style="background-color: {papers[style]}" '
                f'alt="{html.escape(photo.stem)} in {html.escape(style)}"></a>'
                f'<figcaption><b>{html.escape(style)}</b><br>{r["dots"]:,} dots '
                f'&middot; {r["seconds"]:.2f} s<br>{links}</figcaption></figure>')
        sections.append(f'<section><h2>{html.escape(photo.stem)}</h2>\n<div class="renders">\n'
                        + "\n".join(cards) + "\n</div></section>")
    # Cards of at least 150 px fill the row (eight presets side by side in a 1400 px window)
    # and wrap on narrower ones; the square frame letterboxes each thumbnail on its paper.
    (out / "index.html").write_text(f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>stipple gallery</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
body {{ font: 14px sans-serif; margin: 16px; background: #fafafa; }}
h2 {{ font-size: 16px; margin: 20px 0 8px; }}
.renders {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(150px, 1fr));
  gap: 12px; }}
figure {{ margin: 0; min-width: 0; text-align: center; }}
.thumb {{ display: block; box-sizing: border-box; width: 100%; aspect-ratio: 1 / 1;
  object-fit: contain; border: 1px solid #ccc; }}
figcaption {{ font-size: 12px; margin-top: 4px; overflow-wrap: anywhere; }}
</style></head><body>
<h1>stipple gallery</h1>
<p>Every photo of gallery/photos (licenses: gallery/photos/LICENSES.md) in every style preset.
Each output records its effective style and seed.</p>
{chr(10).join(sections)}
</body></html>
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
    parser.add_argument("--thumb", type=int, default=440, help="thumbnail longer side, pixels")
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
    papers = {style: paper_color(args.stipple, style) for style in styles}
    renders = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        jobs = {pool.submit(render, args.stipple, p, s, out, dpi, args.thumb): (p.stem, s)
                for p in photos for s in styles}
        for job in concurrent.futures.as_completed(jobs):
            r = job.result()
            renders[jobs[job]] = r
            print(f"{r['photo']:>20} {r['style']:<10} {r['dots']:>8} dots {r['seconds']:6.2f} s",
                  flush=True)
    write_index(out, photos, styles, papers, renders)
    print(f"{len(renders)} renders in {time.monotonic() - start:.1f} s -> {out / 'index.html'}")


if __name__ == "__main__":
    try:
        main()
    except (RuntimeError, subprocess.CalledProcessError, OSError) as e:
        sys.exit(f"gallery: {e}")
