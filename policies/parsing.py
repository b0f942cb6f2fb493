"""Read an agent's reply: its reasoning and the one action it chose. Both prompts (teacher, student) use it.

The expected reply is reasoning, then ACTION_PHRASE, then the action in
triple backticks:

    The search form is empty, so I start with the destination.
    In summary, the next action I will perform is:
    ```type [14] [Lisbon] [0]```

Variants real models write, and that we accept:
- ''' instead of ``` (and a one-word language tag after an opening fence);
- the phrase in markdown bold or italics (`**In summary, ... is:**`);
- a fence left unclosed at the end of the reply (max_tokens or a stop string cut it);
- single backticks around the action after the phrase, or the action bare on
  the line after the phrase;
- extra text after the action (ignored);
- a click or hover followed by the element's tree line copied in (its role
  and name, each in brackets, after the id): the click on that id, since a
  small model copies the line;
- no phrase at all, when the reply holds exactly one action: one fenced block,
  or one line that is an action by itself.

Anything else raises ParseError naming what was wrong: no action, several
different actions without the phrase, a block with several lines, a block
that is not in the grammar (webenv.actions.parse_action's message).
The action comes back normalised (`str(parse_action(...))`), so `click  [12]`
and `click [12]` count as the same action when the episode checks repeats.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from policies.errors import ParseError
from policies.student_prompt import ACTION_PHRASE
from webenv.actions import Action, ActionParseError, parse_action

_PHRASE = re.compile(r"[*_]*" + re.escape(ACTION_PHRASE).replace(r"\ ", r"\s+") + r"[*_]*\s*:?[*_]*", re.I)
_FENCE = re.compile(r"```|'''")
_INLINE = re.compile(r"^`([^`\n]+)`")
_TAG = re.compile(r"[A-Za-z0-9_+-]{1,20}")
_VERB_LINE = re.compile(r"^\s*(click|type|hover|goto|go_back|go_forward|stop|new_tab|tab_focus|close_tab)\b")


@dataclass(frozen=True)
class ParsedReply:
    reasoning: str
    action: Action

    @property
    def action_text(self) -> str:
        return str(self.action)


def _fenced_blocks(text: str) -> list[tuple[int, int, str]]:
    """(start, end, content) of each fenced block; a last unclosed fence runs to the end of the text."""
    blocks, pos = [], 0
    while (m := _FENCE.search(text, pos)) is not None:
        close = text.find(m.group(0), m.end())
        end = len(text) if close < 0 else close
        blocks.append((m.start(), end if close < 0 else close + 3, text[m.end():end]))
        if close < 0:
            break
        pos = close + 3
    return blocks


_COPIED_LINE = re.compile(r"^\s*(click|hover)\s*(\[[^\]\n]+\])(?:\s*\[[^\]\n]*\])+\s*$")


def _action(text: str) -> Action:
    """parse_action, taking `click [id] [role] [name]...` (the tree line copied in) as `click [id]`."""
    try:
        return parse_action(text)
    except ActionParseError:
        m = _COPIED_LINE.match(text)
        if m is None:
            raise
        return parse_action(f"{m.group(1)} {m.group(2)}")


def _block_action(content: str) -> Action:
    lines = [ln.strip() for ln in content.strip().splitlines() if ln.strip()]
    if len(lines) > 1 and _TAG.fullmatch(lines[0]) and not _VERB_LINE.match(lines[0]):
        lines = lines[1:]  # ```text / ```bash: a language tag before the action
    if not lines:
        raise ParseError("the action block is empty")
    try:
        return _action("\n".join(lines))
    except ActionParseError as e:
        if len(lines) > 1:
            raise ParseError(f"the action block has {len(lines)} lines; give exactly one action") from None
        raise ParseError(f"not an action: {e}") from None


def _after_phrase(rest: str) -> Action:
    """The action following the phrase: fenced, in single backticks, or bare on the next line."""
    stripped = rest.lstrip()
    if _FENCE.match(stripped):
        return _block_action(_fenced_blocks(stripped)[0][2])
    if (m := _INLINE.match(stripped)) is not None:
        return _block_action(m.group(1))
    line = stripped.split("\n", 1)[0].strip().rstrip(".")
    if not line:
        raise ParseError(f"nothing follows '{ACTION_PHRASE}'")
    if (m := _FENCE.search(line)) is not None:  # "is: the search, ```click [3]```" on one line
        return _block_action(_fenced_blocks(stripped)[0][2])
    try:
        return _action(line)
    except ActionParseError as e:
        raise ParseError(f"after '{ACTION_PHRASE}': {e}; put the action in triple backticks") from None


def parse_reply(text: str) -> ParsedReply:
    """Split a reply into reasoning and action; raises ParseError (see the module docstring)."""
    if not isinstance(text, str) or not text.strip():
        raise ParseError("empty reply")
    phrases = list(_PHRASE.finditer(text))
    if phrases:
        m = phrases[-1]  # a model that restates the phrase means the last one
        return ParsedReply(text[: m.start()].strip(), _after_phrase(text[m.end():]))
    blocks = _fenced_blocks(text)
    if blocks:
        actions = []
        for start, _end, content in blocks:
            try:
                actions.append((start, _block_action(content)))
            except ParseError:
                continue
        distinct = {str(a) for _, a in actions}
        if len(distinct) == 1:
            return ParsedReply(text[: actions[0][0]].strip(), actions[0][1])
        if len(distinct) > 1:
            raise ParseError(f"{len(distinct)} different actions and no '{ACTION_PHRASE}'; give exactly one")
        return ParsedReply("", _block_action(blocks[-1][2]))  # raises with the block's own problem
    found = []
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if _VERB_LINE.match(line):
            try:
                found.append((i, parse_action(line.strip())))
            except ActionParseError:
                continue
    if len({str(a) for _, a in found}) == 1:
        i = found[0][0]
        return ParsedReply("\n".join(lines[:i]).strip(), found[0][1])
    if found:
        raise ParseError(f"several action lines and no '{ACTION_PHRASE}'; give exactly one")
    raise ParseError(f"no action found: expected '{ACTION_PHRASE}' and the action in triple backticks")
