"""The scripted teacher: a heuristic agent for the offline web, with a seeded error model.

    from policies.scripted import ScriptedTeacher, ErrorModel
    teacher = ScriptedTeacher(errors="default")   # or "off", "light", "heavy", or an ErrorModel(...)

Modules: tree (reading the accessibility tree), goals (task constraints as
a goal), fields and search_form (filling search forms by role and label),
results (filters and result cards), plans (what page this is, what to do on
it), error_model (configurable mistakes), reasoning (the words for each
step), teacher (the Policy).
"""

from policies.scripted.error_model import ErrorModel, Mistakes
from policies.scripted.goals import Goal, goal_of
from policies.scripted.teacher import ScriptedTeacher

__all__ = ["ErrorModel", "Goal", "Mistakes", "ScriptedTeacher", "goal_of"]
