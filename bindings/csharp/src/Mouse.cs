// HeadMouse: head pose -> pointer motion, face gestures -> clicks (ft_mouse).
// With the Poll sink nothing reaches the OS: call Update and read the event.
// Thread safety: one thread per mouse (the C ABI's).
using System;
using System.Runtime.InteropServices;

namespace Facetrack
{
    public sealed class HeadMouse : IDisposable
    {
        readonly MouseHandle handle;

        /// <summary>Raw holds ft_mouse_config with the library's defaults.</summary>
        public static ft_mouse_config DefaultConfig()
        {
            Native.EnsureCompatible();
            var c = new ft_mouse_config();
            Native.Optional("ft_mouse_config_init", () => { NativeMethods.ft_mouse_config_init(ref c); return 0; });
            return c;
        }

        /// <summary>A mouse bound to `tracker` (null: driven only by Update). hidPath, when
        /// given, replaces config.hid_path (the HID sink's device; copied by the library).</summary>
        public HeadMouse(Tracker tracker, ft_mouse_config config, string hidPath = null)
        {
            Native.EnsureCompatible();
            MouseHandle created = null;
            ft_mouse_config c = config;
            IntPtr path = Native.AllocUtf8(hidPath);
            if (hidPath != null) c.hid_path = path;
            try
            {
                int status = Native.Optional("ft_mouse_create", () => tracker != null
                    ? NativeMethods.ft_mouse_create(tracker.Handle, ref c, out created)
                    : NativeMethods.ft_mouse_create(IntPtr.Zero, ref c, out created));
                FacetrackException.Check(status, null);
            }
            finally
            {
                Native.FreeUtf8(path);
            }
            handle = created;
        }

        int Check(int status)
        {
            if (status >= 0) return status;
            throw FacetrackException.FromStatus(status, Native.Utf8(NativeMethods.ft_mouse_error(handle)));
        }

        /// <summary>Feeds one state (live or replayed) and returns the resulting event.</summary>
        public ft_mouse_event Update(FaceState state)
        {
            ft_state raw = state.Raw;
            var e = new ft_mouse_event();
            e.struct_size = (uint)Marshal.SizeOf(typeof(ft_mouse_event));
            Check(NativeMethods.ft_mouse_update(handle, ref raw, ref e));
            return e;
        }

        public void Recenter() { Check(NativeMethods.ft_mouse_recenter(handle)); }

        public void Dispose() { handle.Dispose(); }
    }
}
