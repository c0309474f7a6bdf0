/* Chunked answers (chunked.h). */
#include "http/chunked.h"
#include "http/respond.h"
#include "http/transport.h"
#include "repr/negotiate.h"

/* The events as a stream: they live as long as their exchange. */
static ssize_t events_read(void *self, char *buf, size_t max)
{
    return srv_events_read(self, buf, max);
}

static int events_ready(void *self) { return srv_events_ready(self); }

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    (void)pos;
    srv_exchange *x = cls;
    srv_http *h = x->http;
    ssize_t n = x->source.read(x->source.self, buf, max);
    if (n < 0)
        return MHD_CONTENT_READER_END_OF_STREAM;
    if (n > 0) {
        x->bytes += (size_t)n;
        srv_conn_phase(h, x->conn, SRV_PHASE_WRITE); /* the clock restarts */
        return n;
    }
    /* Nothing ready: sleep until something is, unless it came since the
     * read. */
    pthread_mutex_lock(&h->lock);
    if (!x->source.ready(x->source.self))
        srv_exchange_park(x);
    pthread_mutex_unlock(&h->lock);
    srv_conn_phase(h, x->conn, SRV_PHASE_WAIT);
    return 0;
}

/* Queues the 200 of x->source, of media type type. */
static enum MHD_Result begin(struct MHD_Connection *c, srv_exchange *x,
                             const char *type)
{
    struct MHD_Response *r = MHD_create_response_from_callback(
        MHD_SIZE_UNKNOWN, 16 * 1024, stream_read, x, NULL);
    if (!r)
        return MHD_NO;
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, type);
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    if (x->events) {
        MHD_add_response_header(r, MHD_HTTP_HEADER_VARY, SRV_VARY);
        /* A buffering proxy (nginx) would hold the events back. */
        MHD_add_response_header(r, "X-Accel-Buffering", "no");
    }
    return srv_respond_queue(c, x, 200, r, 0);
}

enum MHD_Result srv_chunked_stream(struct MHD_Connection *c, srv_exchange *x,
                                   srv_reply *rep)
{
    srv_http *h = x->http;
    x->label = rep->label;
    pthread_mutex_lock(&h->lock);
    x->source = rep->stream;
    x->streaming = 1;
    pthread_mutex_unlock(&h->lock);
    rep->stream = (srv_stream){0};
    return begin(c, x, rep->content_type);
}

enum MHD_Result srv_chunked_events(struct MHD_Connection *c, srv_exchange *x)
{
    x->source = (srv_stream){.read = events_read, .ready = events_ready,
                             .self = x->events};
    return begin(c, x, "text/event-stream");
}
