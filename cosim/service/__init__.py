"""The controller outside the master: a step function and a UDP service (docs/serve.md).

:class:`~cosim.service.controller.Controller` is a scenario's controller as
``u = ctrl.step(t, y)``, giving a run's commands to the bit; :func:`~cosim.service.server.serve`
answers one datagram per step (:mod:`cosim.service.packets`) and logs every exchange into a
run folder (:mod:`cosim.service.session`).
"""

from cosim.service.controller import Controller
from cosim.service.server import serve

__all__ = ["Controller", "serve"]
