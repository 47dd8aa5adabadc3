"""The reports' common form: a Markdown file and a self-contained HTML file (images embedded)
from one list of sections."""

import base64
import html
import os

STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:auto}img{max-width:100%}"
         "table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 8px}")


def image_tag(path):
    """An <img> holding the PNG at `path`."""
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return f'<img alt="{html.escape(os.path.basename(path))}" src="data:image/png;base64,{data}">'


def table_lines(rows):
    """A Markdown table of `rows` (the first is the header) and its HTML."""
    md = ["| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
    md += ["| " + " | ".join(r) + " |" for r in rows[1:]]
    body = ["<table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in rows[0]) + "</tr>"]
    body += ["<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows[1:]]
    return md, body + ["</table>"]


def write(out, stem, title, sections):
    """out/stem.md and out/stem.html: the title, then each section, a dict with `heading`, and
    optionally `text` (a list of paragraphs), `table` (rows, the first the header) and
    `figure` (a PNG's path), in that order. Returns the two paths."""
    md = [f"# {title}"]
    body = [f"<h1>{html.escape(title)}</h1>"]
    for s in sections:
        md += ["", f"## {s['heading']}"]
        body += [f"<h2>{html.escape(s['heading'])}</h2>"]
        for paragraph in s.get("text", []):
            md += ["", paragraph]
            body += [f"<p>{html.escape(paragraph)}</p>"]
        if s.get("table"):
            table_md, table_html = table_lines(s["table"])
            md += [""] + table_md
            body += table_html
        if s.get("figure"):
            md += ["", f"![{s['heading']}]({os.path.basename(s['figure'])})"]
            body += [image_tag(s["figure"])]
    paths = [os.path.join(out, f"{stem}.md"), os.path.join(out, f"{stem}.html")]
    with open(paths[0], "w", encoding="utf-8") as f:
        f.write("\n".join(md) + "\n")
    with open(paths[1], "w", encoding="utf-8") as f:
        f.write(f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{html.escape(title)}"
                f"</title><style>{STYLE}</style></head><body>\n" + "\n".join(body) +
                "\n</body></html>\n")
    return paths
