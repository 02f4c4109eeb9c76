/* xdnd_drop: drops files on a window the way a file manager does, through the XDND protocol
 * (version 5) as its *source*: XdndEnter, XdndPosition, wait for XdndStatus, XdndDrop, answer
 * the target's SelectionRequest for text/uri-list with "file://" URIs (percent-encoded), and
 * wait for XdndFinished. A test helper: xdotool can move and click but not drop files.
 *
 * usage: xdnd_drop [--window-name PREFIX] FILE...
 *   The target is the first window (searching the whole tree) whose WM_NAME starts with PREFIX
 *   (default "ofs-viewer") and that carries the XdndAware property; the drop point is its
 *   centre. Prints one line: "xdnd_drop: accepted N file(s)" or why not.
 * Exit status: 0 dropped and accepted (XdndFinished success), 1 refused by the target (XdndStatus
 * or XdndFinished said no), 2 usage, display or window not found, 3 timed out (5 s per step).
 *
 * Build: cc -o xdnd_drop xdnd_drop.c -lX11 (plain Xlib, no other library).
 */
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static Display* dpy;
static Atom XdndAware, XdndEnter, XdndPosition, XdndStatus, XdndDrop, XdndFinished, XdndLeave, XdndSelection,
    XdndActionCopy, UriList;

static int has_prefix_name(Window w, const char* prefix) {
  char* name = NULL;
  int ok = 0;
  if (XFetchName(dpy, w, &name) && name) {
    ok = strncmp(name, prefix, strlen(prefix)) == 0;
    XFree(name);
  }
  return ok;
}

static int xdnd_version(Window w) {
  Atom type;
  int format;
  unsigned long n, after;
  unsigned char* data = NULL;
  int v = -1;
  if (XGetWindowProperty(dpy, w, XdndAware, 0, 1, False, AnyPropertyType, &type, &format, &n, &after, &data) ==
          Success &&
      data && n == 1 && format == 32)
    v = (int)((long*)data)[0];
  if (data) XFree(data);
  return v;
}

static Window find_target(Window w, const char* prefix, int depth) {
  if (has_prefix_name(w, prefix) && xdnd_version(w) >= 0) return w;
  if (depth > 8) return None;
  Window root, parent, *kids = NULL;
  unsigned int nk = 0;
  Window found = None;
  if (XQueryTree(dpy, w, &root, &parent, &kids, &nk)) {
    for (unsigned int i = 0; i < nk && found == None; ++i) found = find_target(kids[i], prefix, depth + 1);
    if (kids) XFree(kids);
  }
  return found;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

/* The next event, or 0 after `timeout` seconds. */
static int next_event(XEvent* e, double timeout) {
  const double end = now_s() + timeout;
  for (;;) {
    if (XPending(dpy)) {
      XNextEvent(dpy, e);
      return 1;
    }
    const double left = end - now_s();
    if (left <= 0) return 0;
    struct pollfd p = {ConnectionNumber(dpy), POLLIN, 0};
    poll(&p, 1, (int)(left * 1000) + 1);
  }
}

static void send_client(Window target, Atom type, long l0, long l1, long l2, long l3, long l4) {
  XEvent e;
  memset(&e, 0, sizeof e);
  e.xclient.type = ClientMessage;
  e.xclient.display = dpy;
  e.xclient.window = target;
  e.xclient.message_type = type;
  e.xclient.format = 32;
  e.xclient.data.l[0] = l0;
  e.xclient.data.l[1] = l1;
  e.xclient.data.l[2] = l2;
  e.xclient.data.l[3] = l3;
  e.xclient.data.l[4] = l4;
  XSendEvent(dpy, target, False, NoEventMask, &e);
  XFlush(dpy);
}

/* "file://" + the absolute path, each byte outside RFC 3986's unreserved set and '/' as %XX. */
static void append_uri(char** out, size_t* len, const char* path) {
  static const char* hex = "0123456789ABCDEF";
  const size_t need = *len + 7 + 3 * strlen(path) + 3;
  *out = realloc(*out, need);
  size_t at = *len;
  memcpy(*out + at, "file://", 7);
  at += 7;
  for (const unsigned char* p = (const unsigned char*)path; *p; ++p) {
    if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || strchr("-._~/", *p)) {
      (*out)[at++] = (char)*p;
    } else {
      (*out)[at++] = '%';
      (*out)[at++] = hex[*p >> 4];
      (*out)[at++] = hex[*p & 15];
    }
  }
  (*out)[at++] = '\r';
  (*out)[at++] = '\n';
  (*out)[at] = '\0';
  *len = at;
}

int main(int argc, char** argv) {
  const char* prefix = "ofs-viewer";
  int first = 1;
  if (argc > 2 && strcmp(argv[1], "--window-name") == 0) prefix = argv[2], first = 3;
  if (first >= argc) {
    fprintf(stderr, "usage: xdnd_drop [--window-name PREFIX] FILE...\n");
    return 2;
  }
  dpy = XOpenDisplay(NULL);
  if (!dpy) {
    printf("xdnd_drop: cannot open the display\n");
    return 2;
  }
  XdndAware = XInternAtom(dpy, "XdndAware", False);
  XdndEnter = XInternAtom(dpy, "XdndEnter", False);
  XdndPosition = XInternAtom(dpy, "XdndPosition", False);
  XdndStatus = XInternAtom(dpy, "XdndStatus", False);
  XdndDrop = XInternAtom(dpy, "XdndDrop", False);
  XdndFinished = XInternAtom(dpy, "XdndFinished", False);
  XdndLeave = XInternAtom(dpy, "XdndLeave", False);
  XdndSelection = XInternAtom(dpy, "XdndSelection", False);
  XdndActionCopy = XInternAtom(dpy, "XdndActionCopy", False);
  UriList = XInternAtom(dpy, "text/uri-list", False);

  const Window root = DefaultRootWindow(dpy);
  const Window target = find_target(root, prefix, 0);
  if (target == None) {
    printf("xdnd_drop: no XdndAware window named '%s...'\n", prefix);
    return 2;
  }
  const int version = xdnd_version(target) < 5 ? xdnd_version(target) : 5;
  char* uris = NULL;
  size_t ulen = 0;
  for (int i = first; i < argc; ++i) {
    char* abs = realpath(argv[i], NULL);  /* a missing file is dropped as given */
    append_uri(&uris, &ulen, abs ? abs : argv[i]);
    free(abs);
  }

  /* The source window: owns XdndSelection and receives the target's replies. */
  const Window src = XCreateSimpleWindow(dpy, root, 0, 0, 1, 1, 0, 0, 0);
  XSetSelectionOwner(dpy, XdndSelection, src, CurrentTime);
  XWindowAttributes wa;
  XGetWindowAttributes(dpy, target, &wa);
  int rx = 0, ry = 0;
  Window child;
  XTranslateCoordinates(dpy, target, root, wa.width / 2, wa.height / 2, &rx, &ry, &child);

  send_client(target, XdndEnter, (long)src, (long)version << 24, (long)UriList, None, None);
  send_client(target, XdndPosition, (long)src, 0, (rx << 16) | (ry & 0xffff), CurrentTime, (long)XdndActionCopy);
  int dropped = 0, accepted = 0;
  XEvent e;
  for (;;) {
    if (!next_event(&e, 5.0)) {
      printf("xdnd_drop: timed out waiting for the target (%s)\n", dropped ? "XdndFinished" : "XdndStatus");
      return 3;
    }
    if (e.type == ClientMessage && e.xclient.message_type == XdndStatus && !dropped) {
      if (!(e.xclient.data.l[1] & 1)) {
        send_client(target, XdndLeave, (long)src, 0, 0, 0, 0);
        printf("xdnd_drop: the target refuses text/uri-list\n");
        return 1;
      }
      send_client(target, XdndDrop, (long)src, 0, CurrentTime, 0, 0);
      dropped = 1;
    } else if (e.type == SelectionRequest) {
      XSelectionRequestEvent* r = &e.xselectionrequest;
      XEvent reply;
      memset(&reply, 0, sizeof reply);
      reply.xselection.type = SelectionNotify;
      reply.xselection.display = dpy;
      reply.xselection.requestor = r->requestor;
      reply.xselection.selection = r->selection;
      reply.xselection.target = r->target;
      reply.xselection.time = r->time;
      reply.xselection.property = None;
      if (r->selection == XdndSelection && r->target == UriList) {
        const Atom prop = r->property != None ? r->property : r->target;
        XChangeProperty(dpy, r->requestor, prop, UriList, 8, PropModeReplace, (unsigned char*)uris, (int)ulen);
        reply.xselection.property = prop;
      }
      XSendEvent(dpy, r->requestor, False, NoEventMask, &reply);
      XFlush(dpy);
    } else if (e.type == ClientMessage && e.xclient.message_type == XdndFinished) {
      /* XDND 5: bit 0 of l[1] says success; GLFW 3.3 puts the number of bytes it read there,
       * so any non-zero value counts as taken. */
      accepted = e.xclient.data.l[1] != 0;
      break;
    }
  }
  printf(accepted ? "xdnd_drop: accepted %d file(s)\n" : "xdnd_drop: the target did not take the %d file(s)\n",
         argc - first);
  free(uris);
  XDestroyWindow(dpy, src);
  XCloseDisplay(dpy);
  return accepted ? 0 : 1;
}
