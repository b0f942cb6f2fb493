"""The offline booking web: one ASGI app serving 20 booking sites from a seeded SQLite inventory, and the state oracle that grades judges."""
