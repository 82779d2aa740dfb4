"""WaitLoop: one prebuilt rcl wait set instead of an executor, for the lockstep hot path.

rclpy's executors rebuild a wait set and a generator on every spin; this loop builds its wait set
once (given subscriptions, every service of the node, given guard conditions), blocks in rcl_wait
with the GIL released, then drains each ready subscription and serves each ready request. Services
run their own callbacks, except those given a deferred handler (called with request and header, to
answer later with `service.send_response`), and given QoS event handlers (e.g. liveliness).
Single-threaded: every callback runs in the caller.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from contextlib import ExitStack

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy


class WaitLoop:
    """Wait on a node's hot subscriptions, services and guard conditions; dispatch the ready."""

    def __init__(self, node, subscriptions: Iterable = (), guards: Iterable = (),
                 deferred: dict | None = None, events: Iterable = ()):
        self._node = node
        self._deferred = {id(s): h for s, h in (deferred or {}).items()}
        self._subs = list(subscriptions)
        self._guards = list(guards)
        self._events = list(events)  # rclpy EventHandlers (a subscription's event_handlers)
        self._stack: ExitStack | None = None
        self._build()

    def _build(self) -> None:
        self.close()
        self._services = list(self._node.services)
        stack = ExitStack()
        for entity in [*self._subs, *self._services, *self._guards]:
            stack.enter_context(entity.handle)
        for event in self._events:
            stack.enter_context(event)
        stack.enter_context(self._node.context.handle)
        self._stack = stack
        self._sub_handles = [(s.handle, s.msg_type, s.raw, _wants_info(s)) for s in self._subs]
        self._srv_handles = [(s.handle, s, self._deferred.get(id(s))) for s in self._services]
        self._gc_handles = [(g.handle, g.callback) for g in self._guards]
        self._ws = _rclpy.WaitSet(len(self._subs), len(self._guards), 0, 0,
                                  len(self._services), len(self._events),
                                  self._node.context.handle)

    def add_subscription(self, sub) -> None:
        """Add a subscription created after the loop (rebuilds the wait set)."""
        self._subs.append(sub)
        self._build()

    def spin_once(self, timeout_s: float) -> int:
        """Wait up to timeout_s (<0: forever) and dispatch everything ready; returns how many."""
        ws = self._ws
        ws.clear_entities()
        for h, _, _, _ in self._sub_handles:
            ws.add_subscription(h)
        for h, _, _ in self._srv_handles:
            ws.add_service(h)
        for h, _ in self._gc_handles:
            ws.add_guard_condition(h)
        for event in self._events:
            event.add_to_wait_set(ws)
        ws.wait(-1 if timeout_s < 0 else int(timeout_s * 1e9))
        done = 0
        for i, (h, msg_type, raw, callback) in enumerate(self._sub_handles):
            if ws.is_ready("subscription", i):
                done += drain(h, msg_type, raw, callback)
        for i, (h, callback) in enumerate(self._gc_handles):
            if ws.is_ready("guard_condition", i):
                callback()
                done += 1
        for i, (h, srv, deferred) in enumerate(self._srv_handles):
            if ws.is_ready("service", i):
                done += serve(h, srv, deferred)
        for event in self._events:
            if event.is_ready(ws):
                info = event.take_data()
                if info is not None:
                    event.callback(info)
                    done += 1
        return done

    def take_all(self) -> int:
        """Take every message already waiting on the subscriptions (used before closing)."""
        return sum(drain(h, t, raw, cb) for h, t, raw, cb in self._sub_handles)

    def close(self) -> None:
        """Release the handles (call before destroying the node)."""
        if self._stack is not None:
            self._stack.close()
            self._stack = None


def _wants_info(sub) -> Callable:
    """The subscription's callback as callback(taken): message only, or message and info."""
    from rclpy.subscription import Subscription
    cb = sub.callback
    if sub._callback_type is Subscription.CallbackType.WithMessageInfo:
        return lambda taken: cb(*taken)
    return lambda taken: cb(taken[0])


def drain(handle, msg_type, raw: bool, callback: Callable) -> int:
    """Take and handle every message waiting on one subscription."""
    count = 0
    while True:
        taken = handle.take_message(msg_type, raw)
        if taken is None:
            return count
        callback(taken)
        count += 1


def serve(handle, srv, deferred: Callable | None) -> int:
    """Answer one waiting request with the service's callback (or hand it to `deferred`)."""
    taken = handle.service_take_request(srv.srv_type.Request)
    if taken is None or taken[1] is None:
        return 0
    request, header = taken
    if deferred is not None:
        deferred(request, header)
    else:
        srv.send_response(srv.callback(request, srv.srv_type.Response()), header)
    return 1
