"""``workbench explore``: the explorer's page on a Bokeh server, bound to 127.0.0.1 by default,
opened in the user's browser. Each browser tab is its own session; the start design is evaluated
once, before the server answers (which also compiles the numerical kernels on a fresh install)."""

from __future__ import annotations

import sys
from pathlib import Path

from workbench.errors import InputError

DEFAULT_PORT = 5006


def ready_line(url: str) -> str:
    """What the command prints when the page can be opened: "workbench explore: ready at <url> ..."."""
    return f"workbench explore: ready at {url}  (Ctrl-C stops it)"


def serve(design: str | Path | None = None, envelope: str | Path | None = None, *, address: str = "127.0.0.1",
          port: int = DEFAULT_PORT, show: bool = True, save_as: str | Path | None = None) -> int:
    """Serve the explorer until Ctrl-C (or SIGTERM); returns the exit code (0)."""
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.server.server import Server

    from workbench.explorer import model
    from workbench.explorer.page import Explorer, prepare

    start_design, label = model.load_start(design)
    envelopes = model.read_envelopes(envelope) if envelope is not None else []
    if save_as is None:
        save_as = Path(f"{Path(design).stem}_explorer.yaml") if design is not None else Path("explorer_design.yaml")
    print(f"workbench explore: evaluating the start design ({label}) ...", file=sys.stderr, flush=True)
    start = prepare(start_design, label, envelopes, Path(save_as))
    app = Application(FunctionHandler(lambda doc: Explorer(doc, start)))
    try:
        server = Server({"/": app}, address=address, port=port, num_procs=1,
                        allow_websocket_origin=[f"{address}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"])
    except OSError as exc:
        raise InputError(f"cannot listen on {address}:{port} ({exc.strerror}); choose another --port") from None
    server.start()
    url = f"http://{address}:{server.port}/"
    # said once the server's loop runs and answers, not merely when its socket is bound
    server.io_loop.add_callback(lambda: print(ready_line(url), flush=True))
    if show:
        server.io_loop.add_callback(server.show, "/")
    try:
        server.io_loop.start()
    except KeyboardInterrupt:
        print("workbench explore: stopped", file=sys.stderr)
    finally:
        server.stop()
    return 0
