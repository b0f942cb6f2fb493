"""The teacher's few-shot prompt (METHOD.md, trajectory generation) and the step view it renders.

Each step the teacher sees: the task, the current URL, the open tabs, its own
previous actions with the reasoning behind the last few, and the page's
accessibility tree. The rules, the action list and three demonstrations are
the same for every step of every episode, so a vLLM prefix cache keeps them;
the per-step text comes after them. The reply format is shared with the
student (policies.parsing).

The teacher sends each demonstration as a user turn and an assistant turn
(`turns=True`): a chat model then answers the last user turn in the
assistant's format. With the demonstrations inside the system message,
SmolLM2-135M wrote the next prompt section (TASK:, PREVIOUS ACTIONS:, the
tree) instead of a reply on every step it was asked; as turns, it answered
with reasoning and a fenced action (bench/RESULTS.md, issue 22 item 5). The
two-message layout stays for cost estimates (cluster.costs), which count the
same text.

Page text is untrusted (agents browse pages we don't control): a tree line
or a tab title that imitates one of our section headers is indented, and tab
titles are kept to one line, so a page cannot fake a new TASK section.
"""

from __future__ import annotations

from policies.budget import Counter, char_counter, fit_tree
from policies.demos import DEMOS, Demo
from policies.student_prompt import ACTION_PHRASE, defuse_headers

ACTIONS_HELP = """\
click [id]                 click the element with that id
type [id] [text]           clear the field, type the text, then press Enter
type [id] [text] [0]       the same without pressing Enter (for autocomplete boxes and date fields)
hover [id]                 move the pointer over the element
goto [url]                 open a URL in the current tab
go_back / go_forward       browser history
new_tab                    open an empty tab and switch to it
tab_focus [index]          switch to the tab at that index (0 is the first)
close_tab                  close the current tab
stop [answer]              end the task; the answer may be empty when the page itself is the result"""

SYSTEM_RULES = f"""\
You are an agent that completes booking tasks in a web browser, one action at a time.

Each turn you get the task, the current URL, the open tabs, what you did so far and the page's \
accessibility tree. The tree has one element per line: [id] [role] [name] [properties]. Only ids \
that appear in the current tree can be acted on. The whole page is listed, so there is no scrolling.

Actions:
{ACTIONS_HELP}

How to work:
- Read the task's requirements (place, dates, guests, filters, which listing) and check which ones the \
page or the URL already shows.
- Pick suggestions from autocomplete lists instead of relying on typed text; set dates and guest counts \
exactly as asked.
- Never enter personal details, sign in or pay. Reaching the right listing or booking page is the goal.
- If an action did nothing or failed, try a different element instead of repeating it.
- Stop when the page shows every requirement, or when the task cannot be done on this site.

Reply with a few sentences of reasoning about the page and what is still missing, then the phrase \
"{ACTION_PHRASE}:" and exactly one action in triple backticks, for example:
{ACTION_PHRASE}:
```click [12]```
An action names its element by the id alone: `click [12]`, never with the role or name from the tree."""


def _one_line(text: str, limit: int = 600) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def render_step(task: str, url: str, tabs: list[str], tree: str, previous_actions: list[str],
                previous_reasonings: list[str], *, max_reasonings: int = 3, reply_error: str = "") -> str:
    """The per-step text. Every action is listed; only the last `max_reasonings` keep their reasoning.

    `reply_error`: why the last reply was unusable, said after the page. At temperature 0 the same
    prompt gets the same reply, and a step whose reply did not parse leaves the page as it was: without
    the note, SmolLM2-135M wrote the same unusable reply three times and the episode ended."""
    n = len(previous_actions)
    keep_from = n - max(0, max_reasonings)
    lines = []
    for i, action in enumerate(previous_actions):
        why = previous_reasonings[i].strip() if i < len(previous_reasonings) and i >= keep_from else ""
        lines.append(f"{i + 1}. {action}" + (f"\n   reasoning: {_one_line(why)}" if why else ""))
    history = "\n".join(lines) or "None yet"
    tab_text = "\n".join(f"{i}. {_one_line(t, 200)}" for i, t in enumerate(tabs)) or "0. (current tab)"
    note = (f"\n\nYOUR LAST REPLY COULD NOT BE USED: {_one_line(reply_error, 300)}. Reply with your reasoning, "
            f"then \"{ACTION_PHRASE}:\" and one action such as ```click [12]```.") if reply_error else ""
    return (f"TASK: {task}\n\nPREVIOUS ACTIONS:\n{history}\n\nURL: {url}\n\nOPEN TABS:\n{tab_text}\n\n"
            f"ACCESSIBILITY TREE:\n{defuse_headers(tree)}{note}")



def reply_text(reasoning: str, action: str) -> str:
    return f"{reasoning.strip()}\n{ACTION_PHRASE}:\n```{action}```"


def _demo_block(i: int, d: Demo) -> str:
    step = render_step(d.task, d.url, d.tabs, d.tree, [a for _, a in d.previous], [r for r, _ in d.previous])
    return f"=== EXAMPLE {i} ===\n{step}\n\nREPLY:\n{reply_text(d.reasoning, d.action)}"


_SYSTEMS: dict[int, str] = {}


def system_prompt(n_demos: int = 3) -> str:
    """Rules plus the first `n_demos` demonstrations (fewer only when a small context forces it)."""
    n = max(0, min(n_demos, len(DEMOS)))
    if n not in _SYSTEMS:
        if n == 0:
            _SYSTEMS[n] = SYSTEM_RULES
        else:
            blocks = "\n\n".join(_demo_block(i + 1, d) for i, d in enumerate(DEMOS[:n]))
            _SYSTEMS[n] = f"{SYSTEM_RULES}\n\nExamples of one step each:\n\n{blocks}\n\n=== END OF EXAMPLES ==="
    return _SYSTEMS[n]


SYSTEM = system_prompt(3)


def demo_turns(n_demos: int = 3) -> list[dict[str, str]]:
    """The first `n_demos` demonstrations as (user, assistant) message pairs."""
    out: list[dict[str, str]] = []
    for d in DEMOS[: max(0, n_demos)]:
        step = render_step(d.task, d.url, d.tabs, d.tree, [a for _, a in d.previous], [r for r, _ in d.previous])
        out += [{"role": "user", "content": step}, {"role": "assistant", "content": reply_text(d.reasoning, d.action)}]
    return out


def teacher_messages(task: str, url: str, tabs: list[str], tree: str, previous_actions: list[str],
                     previous_reasonings: list[str], *, tree_budget_tokens: int | None = None,
                     max_reasonings: int = 3, count: Counter | None = None, n_demos: int = 3,
                     turns: bool = False, reply_error: str = "") -> list[dict[str, str]]:
    """The messages of this step, the tree cut to its budget: with `turns`, the rules, the demonstrations
    as chat turns and this step last; without, the rules and demonstrations in one system message."""
    if tree_budget_tokens is not None:
        tree = fit_tree(tree, tree_budget_tokens, count or char_counter())
    user = {"role": "user", "content": render_step(task, url, tabs, tree, previous_actions, previous_reasonings,
                                                   max_reasonings=max_reasonings, reply_error=reply_error)}
    if turns:
        return [{"role": "system", "content": SYSTEM_RULES}, *demo_turns(n_demos), user]
    return [{"role": "system", "content": system_prompt(n_demos)}, user]

