#!/usr/bin/env python3
"""Checks a built manual (scripts/docs.sh): every relative link and #anchor of every page resolves
inside the site, and no page loads or links anything from outside (a CDN, a font service).

Usage: check_site_links.py SITE_DIR. Exit 1 with one line per broken link.
"""
import html.parser
import pathlib
import sys
import urllib.parse

# Plain links in prose that may leave the site (none yet: the manual is read offline).
ALLOWED_EXTERNAL_LINKS: set[str] = set()
# Attributes that hold a URL, by tag.
URL_ATTRIBUTES = {"a": "href", "link": "href", "script": "src", "img": "src", "iframe": "src",
                  "source": "src", "embed": "src", "object": "data"}


class Page(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.urls: list[tuple[str, str, int]] = []  # (tag, url, line)

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        for name in ("id", "name"):
            if attributes.get(name):
                self.ids.add(attributes[name])
        url = attributes.get(URL_ATTRIBUTES.get(tag, ""))
        if url is not None:
            self.urls.append((tag, url, self.getpos()[0]))


def parse(path: pathlib.Path) -> Page:
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def main() -> int:
    site = pathlib.Path(sys.argv[1]).resolve()
    # 404.html is served by a web server at any depth, so its links are from the site's root.
    pages = {p: parse(p) for p in sorted(site.rglob("*.html"))
             if "mathjax" not in p.parts and p != site / "404.html"}
    if not pages:
        print(f"check_site_links: no pages in {site}")
        return 1
    problems = []
    for path, page in pages.items():
        where = path.relative_to(site)
        for tag, url, line in page.urls:
            parts = urllib.parse.urlsplit(url)
            if parts.scheme in ("http", "https") or url.startswith("//"):
                if tag != "a" or url not in ALLOWED_EXTERNAL_LINKS:
                    problems.append(f"{where}:{line}: <{tag}> leaves the site: {url}")
                continue
            if parts.scheme in ("mailto", "data"):
                continue
            if parts.scheme or url.startswith("/"):
                problems.append(f"{where}:{line}: <{tag}> not a relative link: {url}")
                continue
            target = (path.parent / urllib.parse.unquote(parts.path)).resolve() if parts.path else path
            if target.is_dir():
                target = target / "index.html"
            if not target.is_file() or site not in (target, *target.parents):
                problems.append(f"{where}:{line}: <{tag}> broken link: {url}")
                continue
            if parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else parse(target).ids
                if urllib.parse.unquote(parts.fragment) not in ids:
                    problems.append(f"{where}:{line}: <{tag}> no anchor #{parts.fragment} in "
                                    f"{target.relative_to(site)}: {url}")
    for problem in problems:
        print(problem)
    print(f"check_site_links: {len(pages)} pages, {sum(len(p.urls) for p in pages.values())} links, "
          f"{len(problems)} broken")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
