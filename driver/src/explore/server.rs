//! The explorer's HTTP server: synchronous (`tiny_http`), one request at a
//! time on 127.0.0.1. A swing costs well under a millisecond, so there is
//! nothing to gain from concurrency.

use super::api::Explorer;
use crate::DriverError;

/// Serves the explorer on 127.0.0.1:`port` until the process is stopped;
/// `ready` gets the page's URL once the socket listens.
pub fn serve(explorer: &Explorer, port: u16, ready: impl FnOnce(&str)) -> Result<(), DriverError> {
    let cannot = |e: &dyn std::fmt::Display| {
        DriverError::Usage(format!(
            "cannot listen on 127.0.0.1:{port}: {e} (pass another --port, or 0 for any free one)"
        ))
    };
    let listener = std::net::TcpListener::bind(("127.0.0.1", port)).map_err(|e| cannot(&e))?;
    let addr = listener.local_addr().map_err(|e| cannot(&e))?;
    no_delay(&listener);
    let server = tiny_http::Server::from_listener(listener, None).map_err(|e| cannot(&e))?;
    ready(&format!("http://{addr}/"));
    for request in server.incoming_requests() {
        let reply = explorer.handle(request.method().as_str(), request.url());
        let mut response =
            tiny_http::Response::from_data(reply.body).with_status_code(reply.status);
        for (name, value) in [
            ("Content-Type", reply.content_type),
            ("Cache-Control", "no-store"),
        ] {
            if let Ok(h) = tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
                response.add_header(h);
            }
        }
        if let Err(e) = request.respond(response) {
            log::warn!("explore: could not answer a request: {e}");
        }
    }
    Ok(())
}

/// TCP_NODELAY on the listening socket, which Linux passes on to the
/// accepted ones. Without it, tiny_http's two writes per response (headers,
/// then body) meet Nagle's algorithm and the browser's delayed ACK, and every
/// answer waits about 40 ms.
fn no_delay(listener: &std::net::TcpListener) {
    if socket2::SockRef::from(listener)
        .set_tcp_nodelay(true)
        .is_err()
    {
        log::warn!("explore: cannot set TCP_NODELAY; answers may be delayed by ~40 ms");
    }
}
