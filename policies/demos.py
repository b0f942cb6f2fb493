"""Three worked steps for the teacher's few-shot prompt: a hotel, a vacation rental and a flight search.

Why these: they are shaped like the offline booking web (sites/catalog.py:
StayLane, Nestaway, SkyScout) and each teaches one habit the task set needs:
picking an autocomplete suggestion rather than trusting typed text, setting
a filter the task asks for before choosing, and stopping only when the page
shows every requirement. The trees follow webenv's format
`[id] [role] [name] [prop: value, ...]`. Written in our own words.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Demo:
    task: str
    url: str
    tabs: list[str]
    tree: str
    previous: list[tuple[str, str]] = field(default_factory=list)  # (reasoning, action) of earlier steps
    reasoning: str = ""
    action: str = ""


HOTEL = Demo(
    task="On StayLane, find a hotel in Lisbon for 2 adults from March 14, 2027 to March 17, 2027.",
    url="http://staylane.test/",
    tabs=["StayLane - compare rooms everywhere (active)"],
    tree="""[2] [banner] [StayLane]
[5] [link] [Sign in]
[9] [heading] [Rooms everywhere, prices you can compare.]
[11] [combobox] [Where are you going?] [value: Lisb, expanded: true]
[12] [listbox] [Suggestions]
[13] [option] [Lisbon, Lisbon District, Portugal]
[14] [option] [Lisboa Oriente Station, Lisbon, Portugal]
[16] [button] [Check-in date]
[17] [button] [Check-out date]
[18] [button] [2 adults · 0 children · 1 room]
[20] [button] [Search stays]""",
    previous=[("The destination box is empty and focused. I type the start of the city name and let the site "
               "suggest matches.", "type [11] [Lisb] [0]")],
    reasoning=("I typed 'Lisb' and the box now offers suggestions. The city itself is option [13]; [14] is a "
               "station, not the city. The site only searches a place picked from this list, so I choose "
               "[13]. Dates and guests come next; the guest button already shows 2 adults."),
    action="click [13]",
)

RENTAL = Demo(
    task=("On Nestaway, find a pet-friendly entire home in Asheville for 4 guests, checking in May 2, 2027 "
          "and out May 6, 2027."),
    url="http://nestaway.test/s/Asheville--NC/homes?checkin=2027-05-02&checkout=2027-05-06&adults=4",
    tabs=["Asheville homes · Nestaway (active)"],
    tree="""[4] [link] [Nestaway]
[7] [button] [Asheville · May 2 – May 6 · 4 guests]
[21] [heading] [212 homes in Asheville]
[23] [button] [Type of place]
[24] [checkbox] [Pets allowed] [checked: false]
[25] [checkbox] [Hot tub] [checked: false]
[26] [checkbox] [Wifi] [checked: false]
[30] [combobox] [Sort by] [value: Recommended]
[41] [link] [Ridge-top cabin with mountain views]
[42] [StaticText] [Entire cabin · 3 bedrooms · $214 night · 4.9 (87)]
[48] [link] [Downtown loft near the river arts district]
[49] [StaticText] [Private room · 1 bedroom · $96 night · 4.7 (203)]""",
    previous=[("The search box shows Asheville; I submit the search to see homes.", "click [15]")],
    reasoning=("The results page has the right place, dates (May 2 to May 6, also in the URL) and 4 guests. "
               "Two requirements are still open: pets and an entire home. The pets filter [24] is unchecked, "
               "so I tick it first; after the list refreshes I will set the type of place and then open a "
               "matching listing."),
    action="click [24]",
)

FLIGHT = Demo(
    task=("On SkyScout, find a nonstop round-trip flight from Chicago to Denver leaving June 10, 2027 and "
          "returning June 13, 2027 for 1 adult, and open the cheapest one."),
    url="http://skyscout.test/flights/CHI-DEN/2027-06-10/2027-06-13/1adults?sort=price_a&fs=stops=0",
    tabs=["CHI to DEN · SkyScout (active)"],
    tree="""[3] [link] [SkyScout]
[6] [button] [Chicago (CHI) to Denver (DEN)]
[8] [button] [Thu, Jun 10 – Sun, Jun 13]
[10] [button] [1 adult, Economy]
[19] [heading] [Flights sorted by price, lowest first]
[20] [checkbox] [Nonstop] [checked: true]
[21] [checkbox] [1 stop] [checked: false]
[33] [link] [Deal details]
[34] [StaticText] [Skyline Air · 7:05 AM – 8:40 AM · nonstop · $148 round trip]
[39] [link] [Deal details]
[40] [StaticText] [Prairie Jet · 11:20 AM – 12:58 PM · nonstop · $163 round trip]""",
    previous=[
        ("The nonstop filter is off; I turn it on.", "click [20]"),
        ("The results are sorted by recommendation; the task wants the cheapest, so I sort by price.", "click [17]"),
    ],
    reasoning=("Everything the task names is set: Chicago to Denver, June 10 out and June 13 back, 1 adult, "
               "nonstop only, and the list is sorted by lowest price, so the first card ($148) is the cheapest. "
               "The task asks me to open it, so I follow its details link rather than stopping on the list."),
    action="click [33]",
)

DEMOS: list[Demo] = [HOTEL, RENTAL, FLIGHT]
