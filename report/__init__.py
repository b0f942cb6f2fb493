"""A run seen in a browser: `rollwright report` and `rollwright experiment`.

Why a package of its own: the report is read by people who look before they read
(a summary, the paper's tables, plots, a trajectory viewer), and it must stay
cheap on a run of any size and safe on data no one vetted (page text, task
text, model output). Modules, one job each:

    load        the run read shard by shard (light rows, verdicts spilled per trajectory shard)
    figures     the run's figures accumulated while the shards pass (SR/CSR, accuracy, curves)
    tables      those figures laid out as the paper's tables (rows of cells)
    plots       matplotlib figures written as SVG files
    curve       one trajectory's CSR curve as a small SVG file (made per trajectory, so hand-built)
    html        the Jinja2 environment (autoescape), the CSP, JSON embedded as inert data
    trajectory  one trajectory's page (steps, screenshots, verdicts)
    viewer      the trajectory list: static pages plus the filtering page
    student     the student-evaluation section (an eval run's, or the one a demo holds in RUN/eval)
    build       the whole report, written under RUN/report/
    serve       the report over HTTP on 127.0.0.1
    experiments the paper's experiments as commands
    cli         `rollwright report`, `rollwright experiment`
"""
