"""TEST DOUBLE for a browser session: a three-page booking site held in memory.

Why a double here: the episode loop's logic (ends, records, error paths) is
tested without Chromium, through the small EnvSession protocol it states;
tests/policies/test_episode_browser.py runs the same loop on real Chromium.
It honours the same contract as webenv.Session: `observe(screenshot=...)`,
`step(action, screenshot=...)`, agent mistakes as `action_error`, a crash as
webenv's BrowserCrashed.
"""

from __future__ import annotations

from rollwright.schema import Tab
from webenv.actions import Click, Type
from webenv.errors import BrowserCrashed  # noqa: F401 - re-exported: the crash the loop lets through
from webenv.observation import Observation

Obs = Observation  # the name the teacher and preflight tests import; the real record, so the double cannot drift


PAGES = {
    "http://staylane.test/": ("StayLane", "[1] [textbox] [Where are you going?] [value: {q}]\n[2] [button] [Search stays]\n"
                                          "[3] [link] [Deals]\n[4] [button] [Add a guest]\n[5] [StaticText] [{g} guests]\n"
                                          "[98] [button] [Broken widget]\n[99] [button] [Crash]"),
    "http://staylane.test/search": ("Hotels in {q}", "[10] [heading] [Hotels in {q}]\n[11] [link] [Hotel Lumiere]\n"
                                                     "[12] [StaticText] [$120 a night]"),
    "http://staylane.test/hotel/lumiere": ("Hotel Lumiere", "[20] [heading] [Hotel Lumiere]\n[21] [button] [Reserve]"),
    "http://staylane.test/deals": ("Deals", "[30] [heading] [Deals]\n[3] [link] [Deals]"),
}
LINKS = {"2": "http://staylane.test/search", "3": "http://staylane.test/deals", "11": "http://staylane.test/hotel/lumiere"}


class MemorySession:
    def __init__(self, url: str = "http://staylane.test/"):
        self.id = "memory-session"
        self.url, self.query, self.guests = url, "", 1
        self.actions: list[str] = []
        self.observed = 0

    def _obs(self, screenshot) -> Observation:
        self.observed += 1
        title, tree = PAGES[self.url]
        q = self.query or ""
        return Observation(url=self.url + (f"?q={q}" if "search" in self.url else ""), title=title.format(q=q),
                   tabs=[Tab(title=title.format(q=q), url=self.url, active=True)],
                   axtree=tree.format(q=q, g=self.guests),
                   screenshot=(b"\x89PNG shot of " + self.url.encode()) if screenshot else None)

    async def observe(self, screenshot: str | None = None) -> Observation:
        return self._obs(screenshot)

    async def step(self, action, *, screenshot: str | None = None) -> Observation:
        self.actions.append(str(action))
        ids = {line.split("]")[0][1:] for line in PAGES[self.url][1].splitlines()}
        error = None
        if isinstance(action, (Click, Type)) and action.id not in ids:
            error = f"no element with id [{action.id}] on this page"
        elif isinstance(action, Click) and action.id == "98":
            raise RuntimeError("the widget threw")
        elif isinstance(action, Click) and action.id == "99":
            raise BrowserCrashed("renderer gone")
        elif isinstance(action, Type):
            self.query = action.text
            if action.enter:
                self.url = LINKS["2"]
        elif isinstance(action, Click) and action.id == "4":
            self.guests += 1  # a stepper: the same click changes the page each time
        elif isinstance(action, Click) and action.id in LINKS:
            self.url = LINKS[action.id]
        obs = self._obs(screenshot)
        obs.action_error = error
        return obs
