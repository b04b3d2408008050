// FacetrackException: a failed ft_* call, with its status code and message.
using System;
using System.Runtime.InteropServices;

namespace Facetrack
{
    public class FacetrackException : Exception
    {
        /// <summary>The ft_status of the failed call (negative, FT_ERR_*).</summary>
        public int Status { get; private set; }

        public FacetrackException(int status, string message) : base(message)
        {
            Status = status;
        }

        /// <summary>Throws for a negative status, with the handle's message (or this thread's).</summary>
        internal static int Check(int status, TrackerHandle tracker)
        {
            if (status >= 0) return status;
            IntPtr text = tracker != null && !tracker.IsInvalid ? NativeMethods.ft_tracker_error(tracker)
                                                                : NativeMethods.ft_last_error();
            throw FromStatus(status, Native.Utf8(text));
        }

        internal static FacetrackException FromStatus(int status, string message)
        {
            if (string.IsNullOrEmpty(message)) message = Native.Utf8(NativeMethods.ft_status_string(status));
            return new FacetrackException(status, message);
        }
    }
}
