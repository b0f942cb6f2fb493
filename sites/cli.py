"""`rollwright sites serve|list`: run the offline web, or list its sites."""

from __future__ import annotations

import json
from datetime import date

import typer


def _today(value: str | None) -> date | None:
    if not value:
        return None
    try:
        return date.fromisoformat(value)
    except ValueError:
        raise typer.BadParameter(f"--today must be YYYY-MM-DD, not {value!r}") from None


def register(app: typer.Typer) -> None:
    sub = typer.Typer(help="The offline booking web: 20 sites in one app, a seeded inventory, the state oracle.",
                      no_args_is_help=True)

    @sub.command("list")
    def _list(as_json: bool = typer.Option(False, "--json", help="print JSON instead of a table"),
              port: int = typer.Option(8700, help="port used in the start URLs")) -> None:
        """List the sites: name, vertical, host and start URL.

        Example: rollwright sites list --json
        """
        from sites.catalog import SITES, start_url

        rows = [{"name": s.name, "title": s.title, "vertical": s.vertical, "host": s.host,
                 "start_url": start_url(s, port), "sells": sorted(s.sells)} for s in SITES]
        if as_json:
            typer.echo(json.dumps(rows, indent=2))
            return
        for r in rows:
            typer.echo(f"{r['name']:<12} {r['vertical']:<17} {r['host']:<24} {r['start_url']}")
        typer.echo(f"{len(rows)} sites")

    @sub.command("serve")
    def _serve(host: str = typer.Option("127.0.0.1", help="address to listen on"),
               port: int = typer.Option(8700, help="port of the sites"),
               oracle_port: int = typer.Option(8701, help="port of the oracle (always on 127.0.0.1)"),
               today: str = typer.Option(None, help="the date the sites consider today (YYYY-MM-DD)"),
               seed: int = typer.Option(0, help="inventory seed"),
               bot_rate: float = typer.Option(0.0, help="chance a results page asks for a bot check"),
               slow_rate: float = typer.Option(0.0, help="chance a page is slow")) -> None:
        """Serve all 20 sites (routed by Host header) and the oracle until Ctrl-C.

        Example: rollwright sites serve --port 8700 --today 2027-01-10
        """
        from sites.errors import SitesError
        from sites.server import SitesServer

        if not 0 <= bot_rate <= 1 or not 0 <= slow_rate <= 1:
            typer.echo("rollwright: --bot-rate and --slow-rate must be between 0 and 1", err=True)
            raise typer.Exit(2)

        def ready(srv: SitesServer) -> None:
            rules = ", ".join(f"MAP {h} {srv.bind_host}" for h in srv.hosts())
            typer.echo(f"serving {len(srv.hosts())} sites on port {srv.port} (today {srv.today}, seed {srv.seed})")
            typer.echo(f"oracle: {srv.oracle_url}  (not reachable from the sites' port)")
            typer.echo("Chromium needs the hosts mapped, e.g.:")
            typer.echo(f'  chromium --host-resolver-rules="{rules}" {srv.start_url("staylane")}')
            typer.echo("Ctrl-C to stop.")

        try:
            srv = SitesServer(port=port, oracle_port=oracle_port, today=_today(today), seed=seed, bot_rate=bot_rate,
                              slow_rate=slow_rate, host=host)
            srv.run_forever(on_ready=ready)
        except SitesError as e:
            typer.echo(f"rollwright: {e}", err=True)
            raise typer.Exit(1) from None
        typer.echo("stopped")

    app.add_typer(sub, name="sites")
